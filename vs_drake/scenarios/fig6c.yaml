# Fig. 6c: Eq. (35), K = 0.4/T_h, n = 10, x_t = 2t
name: "Fig. 6c: Eq. (35), K = 0.4/T_h, n = 10, x_t = 2t"
scheme: proposed
robot: transfer_function
K: [10.0]
Th: 0.04
n: 10
d: 2
target: "2*t"
dx_ref: "0"
x_r0: 0.0
t_final: 30.0
saturation: null
