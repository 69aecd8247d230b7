// wheeled_robot: the paper's differential wheeled robot experiment (Section IV-A, Figure 2).
#include "gpcddp/apps/experiment_cli.hpp"

int main(int argc, char** argv) {
  return gpcddp::apps::experimentMain(argc, argv, "wheeled_robot",
                                      GPCDDP_DATA_DIR "/wheeled_robot.json");
}
