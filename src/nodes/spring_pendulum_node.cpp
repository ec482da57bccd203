// The spring_pendulum simulator node: the generic simulator node running the registry's spring_pendulum.
#include "lagrangian_sim/ros/node_main.h"

int main(int argc, char** argv)
{
  return lagrangian_sim::runSystemNode(argc, argv, "spring_pendulum");
}
