# Fig. 5d: discrete kinematic framework, T_h = 0.04 s, K = 50 (the proposed limit 2/T_h, Eq. 32)
name: "Fig. 5d: discrete kinematic framework, T_h = 0.04 s, K = 50 (the proposed limit 2/T_h, Eq. 32)"
scheme: proposed
robot: integrator
K: [50.0]
Th: 0.04
n: 1
d: 2
target: "2*cos(pi/2*t)"
dx_ref: "0"
x_r0: 0.0
t_final: 20.0
saturation: null
