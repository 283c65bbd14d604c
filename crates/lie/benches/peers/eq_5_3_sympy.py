"""Independent check of Eq 5.2/5.3 brackets with SymPy (a test tool, never a dependency).

Run: sh crates/lie/benches/peers/run_sympy.sh
Prints, for each printed field of Eq 5.3, the largest difference from the bracket derived
from g1, g2 at random points (r_f = 1.375, r_o = 4.25), the same comparison when the
misprinted g3 is bracketed instead, and [g2,[g1,[g1,g2]]] (identically 0).
The Rust test `sphere_sphere_eq_5_3_differences_from_the_print` asserts the same findings.
"""
import random

from sympy import Matrix, N, cos, sec, sin, symbols, tan

uf, vf, uo, vo, psi, rf, ro = symbols("u_f v_f u_o v_o psi r_f r_o")
X = Matrix([uf, vf, uo, vo, psi])
k = 1 / (ro + rf)
g1 = k * Matrix([0, -ro * sec(uf), rf * sin(psi), rf * cos(psi) * sec(uo),
                 ro * tan(uf) - rf * cos(psi) * tan(uo)])
g2 = k * Matrix([ro, 0, rf * cos(psi), -rf * sec(uo) * sin(psi), rf * sin(psi) * tan(uo)])


def br(f, g):
    """Eq 3.3: [f, g] = (dg/dx) f - (df/dx) g."""
    return g.jacobian(X) * f - f.jacobian(X) * g


g3 = br(g1, g2)
g4 = br(g1, g3)
g5 = br(g2, g3)
K2, K3 = 1 / (ro + rf) ** 2, 1 / (ro + rf) ** 3
p3 = K2 * Matrix([0, ro**2 * sec(uf) * tan(uf), -rf**2 * sin(psi) * tan(uf),
                  -rf * ro * cos(psi) * sec(uo) * tan(uf),
                  -ro**2 * sec(uf) ** 2 + rf * (rf + ro * cos(psi) * tan(uf) * tan(uo))])
p4 = K2 * Matrix([0, 0, rf * (ro - rf) * cos(psi), rf * (rf - ro) * sec(uo) * sin(psi),
                  -rf * (rf - ro) * sin(psi) * tan(uo)])
A = rf**2 - 2 * ro**2 * sec(uf) ** 2
p5 = K3 * Matrix([0, ro**3 * sec(uf) * (sec(uf) ** 2 + tan(uf) ** 2), rf * A * sin(psi),
                  rf * cos(psi) * A * sec(uo), A * (ro * tan(uf) - rf * cos(psi) * tan(uo))])


def worst(d, p, i):
    random.seed(1)
    vals = []
    for _ in range(5):
        s = {uf: random.uniform(-1, 1), uo: random.uniform(-1, 1), psi: random.uniform(-1, 1),
             rf: 1.375, ro: 4.25}
        vals.append(abs(N((d[i] - p[i]).subs(s))))
    return max(vals)


for name, d, p in [("[g1,g2]", g3, p3), ("[g1,[g1,g2]]", g4, p4), ("[g2,[g1,g2]]", g5, p5),
                   ("[g1,printed g3]", br(g1, p3), p4), ("[g2,printed g3]", br(g2, p3), p5)]:
    print(name, ["%.1e" % worst(d, p, i) for i in range(5)])
g7 = br(g2, g4)
print("[g2,[g1,[g1,g2]]] at a point:",
      [N(g7[i].subs({uf: 0.3, uo: -0.4, psi: 0.7, rf: 1.375, ro: 4.25})) for i in range(5)])
