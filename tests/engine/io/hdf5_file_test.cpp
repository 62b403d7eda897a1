// Tests for engine/src/io/hdf5_file.cpp.
#include "io/hdf5_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace mudcrack {
namespace {

namespace fs = std::filesystem;

// A 1 MiB tmpfs over a fresh directory (needs root: mounted() false elsewhere), unmounted at the end.
class TinyDisk {
 public:
  TinyDisk() : dir_(fs::temp_directory_path() / ("mudcrack_hdf5_file_test_" + std::to_string(::getpid()))) {
    fs::create_directories(dir_);
    mounted_ = std::system(("mount -t tmpfs -o size=1m tmpfs " + dir_.string() + " 2>/dev/null").c_str()) == 0;
  }
  ~TinyDisk() {
    if (mounted_) std::system(("umount -l " + dir_.string()).c_str());
    fs::remove_all(dir_);
  }
  bool mounted() const { return mounted_; }
  const fs::path& dir() const { return dir_; }
  // Fills the disk to its last block.
  void Fill() const {
    std::ofstream f(dir_ / "filler", std::ios::binary);
    const std::string block(4096, 'f');
    while (f.write(block.data(), block.size())) f.flush();
  }

 private:
  fs::path dir_;
  bool mounted_ = false;
};

// A checkpoint or result file being written as the disk fills: its close fails, and HDF5 1.10's own
// clean-up at exit used to close it again and crash (H5F__close_cb from H5_term_library: a SEGV once
// mudcrackd had stopped cleanly). The process must exit with the code it chose.
TEST(H5File, AFileWhoseCloseFailedOnAFullDiskLetsTheProcessExitWithItsOwnCode) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // a fresh process: HDF5 not yet initialised in it
  TinyDisk disk;
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (not root?)";
  const std::string path = (disk.dir() / "full.h5").string();
  EXPECT_EXIT(
      {
        std::unique_ptr<H5File> f;
        if (!H5File::Open(path, H5File::Mode::kCreate, &f).ok()) std::exit(3);
        disk.Fill();
        f->set_compression(0);
        const std::vector<double> data(1 << 18, 1.5);  // 2 MiB, more than the disk
        for (int k = 0; k < 8; ++k) (void)f->Write("/d" + std::to_string(k), data);
        if (f->Close().ok()) std::exit(4);  // the close must have failed for this to test anything
        std::exit(0);
      },
      testing::ExitedWithCode(0), "");
}

TEST(H5File, AnInMemoryFileReachesTheDiskOnlyOnCloseAndReadsBackLikeAnyOther) {
  const fs::path dir = fs::temp_directory_path() / ("mudcrack_hdf5_memory_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "image.h5").string();
  const std::vector<double> values = {1.0, -2.5, 3.25e-300, 4.0};
  {
    std::unique_ptr<H5File> f;
    ASSERT_TRUE(H5File::Open(path, H5File::Mode::kCreateInMemory, &f).ok());
    ASSERT_TRUE(f->Write("/g/values", values).ok());
    ASSERT_TRUE(f->WriteAttribute("/", "label", std::string("in memory")).ok());
    EXPECT_FALSE(fs::exists(path)) << "nothing is on disk before the close";
    ASSERT_TRUE(f->Close().ok());
  }
  std::unique_ptr<H5File> r;
  ASSERT_TRUE(H5File::Open(path, H5File::Mode::kRead, &r).ok());
  std::vector<double> back;
  ASSERT_TRUE(r->Read("/g/values", &back).ok());
  EXPECT_EQ(back, values);
  std::string label;
  ASSERT_TRUE(r->ReadAttribute("/", "label", &label).ok());
  EXPECT_EQ(label, "in memory");
  r.reset();
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << "no temporary file stays";
  fs::remove_all(dir);
}

// The checkpoint's path: on a full disk its close fails with a message, and neither a file, a temporary
// nor an open file inside the HDF5 library is left (a file on disk whose close fails stays held there:
// LeakSanitizer's report in mudcrackd after the full-disk test).
TEST(H5File, AnInMemoryFileOnAFullDiskFailsItsCloseAndLeavesNoFileAndNoLibraryState) {
  TinyDisk disk;
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (not root?)";
  const std::string path = (disk.dir() / "full.h5").string();
  const int64_t open_before = H5File::OpenFileCount();
  std::unique_ptr<H5File> f;
  ASSERT_TRUE(H5File::Open(path, H5File::Mode::kCreateInMemory, &f).ok());
  disk.Fill();
  ASSERT_TRUE(f->Write("/d", std::vector<double>(1 << 18, 1.5)).ok());  // 2 MiB, more than the disk
  const Status st = f->Close();
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("full.h5"), std::string::npos) << st.message();
  EXPECT_EQ(H5File::OpenFileCount(), open_before);
  for (const auto& e : fs::directory_iterator(disk.dir()))
    EXPECT_EQ(e.path().filename().string(), "filler") << "left behind: " << e.path();
}

}  // namespace
}  // namespace mudcrack
