# Martin & Moyce (1952) dam break in 2D (README.md): prep -> run -> post -> validate.py,
# which writes out/validation.json (the contract: ../README.md; stage rules: ../pipeline.mk).
#   make                    the medium resolution (a/20, the .geo's own size), with the volume
#                           correction against the initial volume (solver.volume_reference)
#   make RES=medium-scheme  the same without it: the scheme's own volume loss
#   make RES=demo|fine      a/10 (the CI resolution) or a/40
#   make refinement         a/10, a/20, a/40 at dt 2, 1, 0.5 ms, then the refinement table and plot (refinement.py)
#   make RES=coarse         a/6: the 2D run that ../dambreak-3d's demo (a/6) is compared with
RESOLUTIONS := coarse demo medium medium-scheme fine demo-dt2
RES ?= medium
# a = 0.05715 m: h = a/6, a/10, a/20 (dambreak.geo), a/40.
# coarse and demo are the 2D runs ../dambreak-3d compares with at a/6 and a/10: the same
# remesh rules as the 3D case, whose case.toml sets solver.wall_touch_distance = 0.6 (the
# new-wall-cells rule; ../dambreak-3d/README.md, session 9).
VARIANT_coarse := mesh.size=0.009525 solver.wall_touch_distance=0.6
VARIANT_demo := mesh.size=0.005715 solver.wall_touch_distance=0.6
# medium: the remesher restores the initial water volume, as the production cases do
# (../vajont): the FIC continuity loses volume at O(dt) where the flow accelerates (README,
# "Where the volume goes"), 11% by the fall back at dt = 1 ms. Every other resolution
# (the refinement ladder, the 2D runs ../dambreak-3d compares with) runs the scheme alone.
VARIANT_medium := solver.volume_reference='"initial"'
VARIANT_medium-scheme :=
# fine: to T = 3.2 only (the compared range; the whole 0.65 s would be ~30 min here, 1 thread).
VARIANT_fine := mesh.size=0.00142875 solver.dt=5.0e-4 solver.end_time=0.175
# The refinement study's coarse rung: demo's mesh at dt 2 ms. The study refines space and time
# together at a fixed dt / h (2, 1, 0.5 ms at a/10, a/20, a/40): the scheme's own volume loss
# is first order in dt (README), so with demo's 1 ms the a/10 and a/20 rungs would differ in
# h only and their volume drifts would compare the time step, not the discretization.
VARIANT_demo-dt2 := mesh.size=0.005715 solver.dt=2.0e-3
INPUTS := dambreak.geo
VALIDATE := validate.py

include ../pipeline.mk

REFINEMENT := demo-dt2 medium-scheme fine
.PHONY: refinement
refinement: refinement.py ../../scripts/lab_validation.py
	@for r in $(REFINEMENT); do $(MAKE) --no-print-directory RES=$$r post || exit 1; done
	$(PYTHON) refinement.py $(REFINEMENT)

# The shared measurements of the issue-3 lab cases.
out/validation.json: ../../scripts/lab_validation.py
