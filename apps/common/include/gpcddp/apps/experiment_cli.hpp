#pragma once
// The command line shared by the experiment programs (wheeled_robot, quadrotor):
//   --config FILE  --method all|gpc_cddp|gpc_mpc_cddp|mpc_cddp  --realizations R  --seed S
//   --threads T  --out FILE.h5  [--overwrite]
// Bad input: one-line error naming the option or scenario field, exit status 2, no output file.

#include <string>

namespace gpcddp::apps {

/// Runs the experiment program for `model` ("wheeled_robot" or "quadrotor"); returns the exit code.
int experimentMain(int argc, char** argv, const std::string& model,
                   const std::string& defaultConfig);

}  // namespace gpcddp::apps
