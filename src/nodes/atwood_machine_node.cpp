// The atwood_machine simulator node: the system's definition, run by the generic simulator node.
#include "lagrangian_sim/ros/run_system.h"
#include "lagrangian_sim/systems/atwood_machine.h"

int main(int argc, char** argv)
{
  return lagrangian_sim::runSystemNode<lagrangian_sim::AtwoodMachine>(argc, argv);
}
