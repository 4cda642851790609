# Fig. 7b: Eq. (35), n = 10, x_t = 2 sin(pi t/2), dx_ref = 2 sin(pi t/2) - 2t
name: "Fig. 7b: Eq. (35), n = 10, x_t = 2 sin(pi t/2), dx_ref = 2 sin(pi t/2) - 2t"
scheme: proposed
robot: transfer_function
K: [10.0]
Th: 0.04
n: 10
d: 2
target: "2*sin(pi/2*t)"
dx_ref: "2*sin(pi/2*t) - 2*t"
x_r0: 0.0
t_final: 30.0
saturation: null
Kd: [0.5]  # used by the pd scheme (Ref. [13]) only
