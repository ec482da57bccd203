#!/usr/bin/python3
"""What Gym's CartPole integration does to the energy (not a test: the figure goes in docs/system_files.md).

Gym's cartpole.py steps the Florian (2007) equations with explicit Euler at tau = 0.02 s (its default
kinematics_integrator "euler"; "semi-implicit" updates the velocity first). Here both, with Gym's parameters
(m_c = 1, m_p = 0.1 kg, half-length l = 0.5 m, g = 9.8), no force and no episode end, from the rest state of
system_files/cart_pole.yaml (theta = 0.1 rad from upright): E = T + U at 1, 10, 100 and 1000 s against E(0).
test_rigid_bodies runs the same file with the package's default integrator over 1000 s.

  /usr/bin/python3 bench/cart_pole_euler.py
"""
import math

MC, MP, L, G, TAU = 1.0, 0.1, 0.5, 9.8, 0.02


def acceleration(theta, theta_dot, force=0.0):
    total = MC + MP
    temp = (force + MP * L * theta_dot ** 2 * math.sin(theta)) / total
    theta_acc = (G * math.sin(theta) - math.cos(theta) * temp) / (L * (4.0 / 3.0 - MP * math.cos(theta) ** 2 / total))
    return temp - MP * L * theta_acc * math.cos(theta) / total, theta_acc


def energy(x_dot, theta, theta_dot):
    kinetic = (0.5 * (MC + MP) * x_dot ** 2 + MP * L * x_dot * theta_dot * math.cos(theta)
               + 2.0 / 3.0 * MP * L ** 2 * theta_dot ** 2)
    return kinetic + MP * G * L * math.cos(theta)


def run(semi_implicit):
    x, x_dot, theta, theta_dot = 0.0, 0.0, 0.1, 0.0
    e0 = energy(x_dot, theta, theta_dot)
    out = {}
    for step in range(1, 50001):
        x_acc, theta_acc = acceleration(theta, theta_dot)
        if semi_implicit:
            x_dot += TAU * x_acc
            x += TAU * x_dot
            theta_dot += TAU * theta_acc
            theta += TAU * theta_dot
        else:  # as Gym's "euler": positions from the old velocities
            x += TAU * x_dot
            x_dot += TAU * x_acc
            theta += TAU * theta_dot
            theta_dot += TAU * theta_acc
        if step in (50, 500, 5000, 50000):
            out[step * TAU] = energy(x_dot, theta, theta_dot) - e0
    return e0, out


for name, semi in (("euler (Gym's default)", False), ("semi-implicit euler", True)):
    e0, out = run(semi)
    print("%-22s E(0) = %.6f J; E(t) - E(0): %s" % (name, e0, ", ".join("%g s: %.3g J" % kv for kv in out.items())))
