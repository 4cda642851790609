# Fig. 11: turntable, K_x = 3, K_y = 4, d = 2
# Section 6.2: the Cartesian robot (continuous MultibodyPlant) tracks the turntable
# marker (radius 0.177 m, omega = 2 pi / 2.5 rad/s) in X and Y; PI velocity loops at
# T_s = T_h / n = 1 ms; saturation 1.5 m/s; the camera measured geometrically.
name: "Fig. 11: turntable, K_x = 3, K_y = 4, d = 2"
scheme: proposed
robot: cartesian_urdf
target: turntable
K: [3.0, 4.0]
Th: 0.04
n: 40
d: 2
dx_ref: "0"
x_r0: [0.177, 0.0]  # the camera starts above the marker
t_final: 10.0
saturation: 1.5
