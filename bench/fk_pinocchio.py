"""Batched forward kinematics from Python: cfree.Robot.fk against a Pinocchio loop on the Panda
(python bench/fk_pinocchio.py; needs pin and ../shared/data/robots)."""
import time, numpy as np, cfree, pinocchio as pin
import sys
d = (sys.argv[1] if len(sys.argv) > 1 else "../shared/data/robots") + "/panda/"
r=cfree.Robot.from_urdf(d+"panda.urdf", spheres=d+"panda_spherized.urdf")
m=pin.buildModelFromUrdf(d+"panda.urdf"); data=m.createData()
rng=np.random.default_rng(0); n=20000
qs=r.lower+(r.upper-r.lower)*rng.random((n,r.dim))
t=time.perf_counter(); P=r.fk(qs); tc=time.perf_counter()-t
t=time.perf_counter()
for q in qs: pin.framesForwardKinematics(m,data,q)
tp=time.perf_counter()-t
print(f"panda, {n} configurations: cfree fk batched {n/tc:,.0f}/s ({len(r.link_names)} link poses each, 4x4 out); pinocchio framesForwardKinematics loop {n/tp:,.0f}/s ({m.nframes} frames)")

t=time.perf_counter(); v=r.is_valid(qs); tv=time.perf_counter()-t
print(f"cfree is_valid batched (self-collision only): {n/tv:,.0f}/s")
