#pragma once
/// @file mujoco_episode.hpp
/// The embedded default experience source: navigate-reach-grasp-lift episodes of a robot file's
/// robot in a MuJoCo physics simulation of a kitchen table and an object (dissertation 3.2.1).

#include "arplace/robot/robot.hpp"
#include "arplace/sim/episode.hpp"

#include <memory>
#include <string>

namespace arplace {

struct MujocoEpisodeOptions {
  double tableHeight = 0.727;          ///< [m] (3.2.1)
  double navPositionSigma = 0.02;      ///< navigation error per axis [m] (3.2.3: a few cm)
  double navHeadingSigma = 0.035;      ///< navigation heading error [rad] (about 2 deg, |.| <= 5 deg)
  double maxReachTime = 8.0;           ///< controller gives up (controller_stuck) after this [s]
  double liftHeight = 0.10;            ///< success iff the object ends this much above the table [m]
};

/// One MuJoCo world per runner (not thread-safe; gathering makes one per thread).
class MujocoEpisodeRunner : public EpisodeRunner {
 public:
  MujocoEpisodeRunner(const RobotDescription& robot, const MujocoEpisodeOptions& options = {});
  ~MujocoEpisodeRunner() override;
  EpisodeResult run(const EpisodeRequest& request) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A factory of MujocoEpisodeRunner for gathering with several threads.
EpisodeRunnerFactory mujocoRunnerFactory(const RobotDescription& robot, const MujocoEpisodeOptions& options = {});

}  // namespace arplace
