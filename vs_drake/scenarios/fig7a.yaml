# Fig. 7a: Eq. (35), n = 10, x_t = 2t, dx_ref = t
name: "Fig. 7a: Eq. (35), n = 10, x_t = 2t, dx_ref = t"
scheme: proposed
robot: transfer_function
K: [10.0]
Th: 0.04
n: 10
d: 2
target: "2*t"
dx_ref: "t"
x_r0: 0.0
t_final: 30.0
saturation: null
Kd: [0.5]  # used by the pd scheme (Ref. [13]) only
