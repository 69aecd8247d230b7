// car: the worked example of your own model (docs/own_model.md). Registers the car of
// car_model.hpp and runs the experiment program on it: the same command line, scenario schema
// and HDF5 file as wheeled_robot and quadrotor.
#include "car_model.hpp"
#include "gpcddp/apps/experiment_cli.hpp"

int main(int argc, char** argv) {
  gpcddp::apps::registerModel(car_example::carModelEntry());
  return gpcddp::apps::experimentMain(argc, argv, "car", GPCDDP_DATA_DIR "/car.json");
}
