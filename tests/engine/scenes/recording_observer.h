// Shared by the loading scenes' tests: an observer that keeps every sample and every bond break.
#ifndef MUDCRACK_TESTS_ENGINE_SCENES_RECORDING_OBSERVER_H_
#define MUDCRACK_TESTS_ENGINE_SCENES_RECORDING_OBSERVER_H_

#include <vector>

#include "mudcrack/observer.h"

namespace mudcrack {

class RecordingObserver : public Observer {
 public:
  void OnSample(const Model&, const State&, const Sample& s) override { samples.push_back(s); }
  void OnBreak(const Model&, const State&, const BreakEvent& e) override { breaks.push_back(e); }
  std::vector<Sample> samples;
  std::vector<BreakEvent> breaks;
};

}  // namespace mudcrack

#endif  // MUDCRACK_TESTS_ENGINE_SCENES_RECORDING_OBSERVER_H_
