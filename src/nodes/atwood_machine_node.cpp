// The atwood_machine simulator node: the generic simulator node running the registry's atwood_machine.
#include "lagrangian_sim/ros/node_main.h"

int main(int argc, char** argv)
{
  return lagrangian_sim::runSystemNode(argc, argv, "atwood_machine");
}
