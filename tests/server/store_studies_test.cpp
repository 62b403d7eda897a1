// Tests for server/store_studies.cpp.
#include <gtest/gtest.h>

#include "metadata_store.h"
#include "test_support.h"

namespace mudcrack::server {
namespace {

using testing::TempDir;

class StoreStudiesTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(MetadataStore::Open(dir_ / "store.db", &store_).ok()); }

  std::vector<JobRecord> Children(int n) {
    std::vector<JobRecord> out;
    for (int k = 0; k < n; ++k) {
      JobRecord j;
      j.owner = "alice";
      j.scene = "drying";
      j.case_json = "{\"seed\": \"" + std::to_string(k + 1) + "\"}";
      j.study_label = "seed=" + std::to_string(k + 1);
      out.push_back(j);
    }
    return out;
  }
  StudyRecord Study(const std::string& request_id = "") {
    StudyRecord s;
    s.owner = "alice";
    s.kind = "ensemble";
    s.plan_json = "{\"kind\":\"ensemble\",\"members\":3}";
    s.base_case_json = "{}";
    s.request_id = request_id;
    s.slurm.partition = "debug";
    s.slurm.cores_per_run = 2;
    return s;
  }

  TempDir dir_;
  std::unique_ptr<MetadataStore> store_;
};

TEST_F(StoreStudiesTest, AStudyIsStoredWithAllItsChildrenQueuedInStudyOrder) {
  StudyRecord s = Study();
  std::vector<JobRecord> children = Children(3);
  bool existed = true;
  ASSERT_TRUE(store_->InsertStudy(&s, &children, &existed).ok());
  EXPECT_FALSE(existed);
  EXPECT_GT(s.id, 0);
  StudyRecord back;
  ASSERT_TRUE(store_->GetStudy(s.id, &back).ok());
  EXPECT_EQ(back.kind, "ensemble");
  EXPECT_EQ(back.children, 3);
  EXPECT_EQ(back.slurm.partition, "debug");
  EXPECT_EQ(back.slurm.cores_per_run, 2);
  std::vector<JobRecord> stored;
  ASSERT_TRUE(store_->StudyChildren(s.id, &stored).ok());
  ASSERT_EQ(stored.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(stored[k].study_id, s.id);
    EXPECT_EQ(stored[k].study_index, k);
    EXPECT_EQ(stored[k].study_label, "seed=" + std::to_string(k + 1));
    EXPECT_EQ(stored[k].state, JobState::kQueued);
    EXPECT_EQ(stored[k].id, children[k].id);
  }
  // the children are ordinary queued jobs of the owner (quotas and the scheduler see them)
  int64_t queued = 0;
  ASSERT_TRUE(store_->CountJobs("alice", JobState::kQueued, &queued).ok());
  EXPECT_EQ(queued, 3);
}

TEST_F(StoreStudiesTest, TheSameRequestIdReturnsTheFirstStudyAndAddsNoChildren) {
  StudyRecord a = Study("r-1");
  std::vector<JobRecord> ca = Children(2);
  bool existed = false;
  ASSERT_TRUE(store_->InsertStudy(&a, &ca, &existed).ok());
  StudyRecord b = Study("r-1");
  std::vector<JobRecord> cb = Children(2);
  ASSERT_TRUE(store_->InsertStudy(&b, &cb, &existed).ok());
  EXPECT_TRUE(existed);
  EXPECT_EQ(b.id, a.id);
  int64_t queued = 0;
  ASSERT_TRUE(store_->CountJobs("alice", JobState::kQueued, &queued).ok());
  EXPECT_EQ(queued, 2);
}

TEST_F(StoreStudiesTest, AJobOfItsOwnBelongsToNoStudy) {
  JobRecord j;
  j.owner = "alice";
  j.case_json = "{}";
  bool existed = false;
  ASSERT_TRUE(store_->InsertJob(&j, &existed).ok());
  JobRecord back;
  ASSERT_TRUE(store_->GetJob(j.id, &back).ok());
  EXPECT_EQ(back.study_id, 0);
  EXPECT_EQ(back.study_label, "");
}

TEST_F(StoreStudiesTest, ACancelMarkListsTheStudyUntilEveryChildEnded) {
  StudyRecord s = Study();
  std::vector<JobRecord> children = Children(2);
  bool existed = false;
  ASSERT_TRUE(store_->InsertStudy(&s, &children, &existed).ok());
  std::vector<int64_t> ids;
  ASSERT_TRUE(store_->StudiesBeingCancelled(&ids).ok());
  EXPECT_TRUE(ids.empty());
  ASSERT_TRUE(store_->SetStudyCancelRequested(s.id).ok());
  ASSERT_TRUE(store_->StudiesBeingCancelled(&ids).ok());
  EXPECT_EQ(ids, std::vector<int64_t>{s.id});
  bool applied = false;
  for (const JobRecord& c : children) ASSERT_TRUE(store_->CancelIfQueued(c.id, "cancelled", &applied).ok());
  ASSERT_TRUE(store_->StudiesBeingCancelled(&ids).ok());
  EXPECT_TRUE(ids.empty());
  EXPECT_EQ(store_->SetStudyCancelRequested(s.id + 100).code, ErrorCode::kNotFound);
}

TEST_F(StoreStudiesTest, TheExecutorHandleIsKeptOnTheJob) {
  StudyRecord s = Study();
  std::vector<JobRecord> children = Children(1);
  bool existed = false;
  ASSERT_TRUE(store_->InsertStudy(&s, &children, &existed).ok());
  ASSERT_TRUE(store_->SetExecutorRef(children[0].id, "4711").ok());
  JobRecord back;
  ASSERT_TRUE(store_->GetJob(children[0].id, &back).ok());
  EXPECT_EQ(back.executor_ref, "4711");
  EXPECT_EQ(store_->SetExecutorRef(999, "1").code, ErrorCode::kNotFound);
}

TEST_F(StoreStudiesTest, ListingShowsOnlyTheOwnersStudiesNewestFirst) {
  for (const char* owner : {"alice", "bob", "alice"}) {
    StudyRecord s = Study();
    s.owner = owner;
    std::vector<JobRecord> children = Children(1);
    for (JobRecord& c : children) c.owner = owner;
    bool existed = false;
    ASSERT_TRUE(store_->InsertStudy(&s, &children, &existed).ok());
  }
  std::vector<StudyRecord> list;
  ASSERT_TRUE(store_->ListStudies("alice", 10, &list).ok());
  ASSERT_EQ(list.size(), 2u);
  EXPECT_GT(list[0].id, list[1].id);
  ASSERT_TRUE(store_->ListStudies("", 10, &list).ok());
  EXPECT_EQ(list.size(), 3u);
}

TEST_F(StoreStudiesTest, AGrowingStudyTakesChildrenAtTheirIndicesAndKeepsItsProgress) {
  StudyRecord s = Study();
  s.kind = "calibration";
  s.progress_json = R"({"evaluations":0})";
  std::vector<JobRecord> none;
  bool existed = false;
  ASSERT_TRUE(store_->InsertStudy(&s, &none, &existed).ok());
  std::vector<JobRecord> later = Children(2);
  later[0].study_index = 4;
  later[1].study_index = 5;
  ASSERT_TRUE(store_->AddStudyChildren(s.id, &later).ok());
  EXPECT_GT(later[1].id, later[0].id);
  ASSERT_TRUE(store_->SetStudyProgress(s.id, R"({"evaluations":3})").ok());
  StudyRecord back;
  ASSERT_TRUE(store_->GetStudy(s.id, &back).ok());
  EXPECT_EQ(back.children, 2);
  EXPECT_EQ(back.progress_json, R"({"evaluations":3})");
  std::vector<JobRecord> children;
  ASSERT_TRUE(store_->StudyChildren(s.id, &children).ok());
  ASSERT_EQ(children.size(), 2u);
  EXPECT_EQ(children[0].study_index, 4);
  EXPECT_EQ(children[1].study_label, "seed=2");
  std::vector<StudyRecord> calibrations;
  ASSERT_TRUE(store_->StudiesOfKind("calibration", &calibrations).ok());
  ASSERT_EQ(calibrations.size(), 1u);
  EXPECT_EQ(calibrations[0].id, s.id);
  EXPECT_EQ(store_->AddStudyChildren(s.id + 1, &later).code, ErrorCode::kInternal);  // no such study
}

}  // namespace
}  // namespace mudcrack::server
