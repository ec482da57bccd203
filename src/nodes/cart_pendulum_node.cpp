// The cart_pendulum simulator node: the generic simulator node running the registry's cart_pendulum.
#include "lagrangian_sim/ros/node_main.h"

int main(int argc, char** argv)
{
  return lagrangian_sim::runSystemNode(argc, argv, "cart_pendulum");
}
