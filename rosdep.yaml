# rosdep keys of package.xml that the official rosdep database (ros/rosdistro rosdep/*.yaml) does not have, for the
# platforms ROS 1 users are on. To let rosdep resolve them, add this file as a source once:
#
#   echo "yaml file://$PWD/rosdep.yaml" | sudo tee /etc/ros/rosdep/sources.list.d/50-lagrangian_sim.list
#   rosdep update && rosdep install --from-paths . --ignore-src -y
#
# scripts/setup reads the running Debian release's entries from here (one line per key, as written). The Ubuntu
# entries are the package names of those releases' archives; README.md (Platforms) says what was verified where.
# xbyak is optional (without it the expression programs are interpreted): [] where a release does not package it.
sundials: {debian: {bookworm: [libsundials-dev], trixie: [libsundials-dev]}, ubuntu: {focal: [libsundials-dev], jammy: [libsundials-dev], noble: [libsundials-dev]}}
ginac: {debian: {bookworm: [libginac-dev], trixie: [libginac-dev]}, ubuntu: {focal: [libginac-dev], jammy: [libginac-dev], noble: [libginac-dev]}}
xbyak: {debian: {bookworm: [libxbyak-dev], trixie: [libxbyak-dev]}, ubuntu: {focal: [], jammy: [libxbyak-dev], noble: [libxbyak-dev]}}
# MuJoCo is a benchmark anchor only (lagrangian_sim_chain_bench leaves its rows out without it): [] where a release
# does not package it, or where its packaging was not checked.
mujoco: {debian: {bookworm: [libmujoco-dev], trixie: [libmujoco-dev]}, ubuntu: {focal: [], jammy: [], noble: []}}
