// lagrangian_node: the generic simulator node running the system of the file in ~system_file.
#include "lagrangian_sim/ros/node_main.h"

int main(int argc, char** argv)
{
  return lagrangian_sim::runSystemFileNode(argc, argv);
}
