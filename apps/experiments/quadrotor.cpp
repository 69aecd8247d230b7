// quadrotor: the paper's quadrotor experiment (Section IV-B, Figure 3).
#include "gpcddp/apps/experiment_cli.hpp"

int main(int argc, char** argv) {
  return gpcddp::apps::experimentMain(argc, argv, "quadrotor", GPCDDP_DATA_DIR "/quadrotor.json");
}
