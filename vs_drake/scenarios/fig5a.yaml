# Fig. 5a: discrete kinematic framework, T_h = 0.04 s, K = 1
name: "Fig. 5a: discrete kinematic framework, T_h = 0.04 s, K = 1"
scheme: proposed
robot: integrator
K: [1.0]
Th: 0.04
n: 1
d: 2
target: "2*cos(pi/2*t)"
dx_ref: "0"
x_r0: 0.0
t_final: 20.0
saturation: null
