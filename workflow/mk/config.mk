# Case parameters (defaults = the study's; SPEC.md 2) and where runs go.
SCENE   ?= paper
# Contact stiffness and time step (workflow/presets; measured errors: docs/measured/accuracy.md)
ACCURACY ?= reference
MODE    ?= particles
THETA   ?= 24
FREQ    ?= 0.1
GAMMA   ?= 0.5
NPHASE  ?= 8
# Vibrated cycles: the study's scene runs each case until it is steady and samples a time
# in t0 (CYCLES=auto, docs/pipeline.md "CYCLES=auto"); the small test scenes a count.
CYCLES  ?= $(if $(filter paper,$(SCENE)),auto,20)
THETAS  ?= 19 24
FREQS   ?= 0.1 0.2 1 10
# NV angles of the inertial-branch calibration (make calibrate, workflow/mk/calibrate.mk)
CAL_THETAS ?= 22 23 24 25
# Further options of every chutepost flowcurve, e.g. FLOWCURVE_ARGS="--phi-c 0.58 --b 0.2"
FLOWCURVE_ARGS ?=
# The scene's window-to-window scatter of window-mean velocities, which widens their SEs
# in the findings, the report and the preset table (docs/pipeline.md "Window-to-window
# scatter"): its main measurement, then those at other angles (window-scatter-SCENE-THETA.json),
# comma-separated; none without a measurement for the scene.
comma := ,
scatter_files = $(wildcard docs/measured/window-scatter-$(SCENE).json) \
  $(if $(wildcard docs/measured/window-scatter-$(SCENE).json),$(wildcard docs/measured/window-scatter-$(SCENE)-*.json))
WINDOW_SCATTER ?= $(or $(subst $() ,$(comma),$(strip $(scatter_files))),none)
NP      ?= 2
# One rank is not bound to a core: OpenMPI binds a 1-rank job to core 0 by default, and two
# such runs side by side (two sweeps, ctest -j 2) then share that core at half speed each.
MPIRUN  ?= mpirun -np $(NP)$(if $(filter 1,$(NP)), --bind-to none)
RUNS    ?= runs
# Further deck parameters for every stage, e.g. VARS="atom_format=text atom_ext=txt"
VARS    ?=
# Debian's python3 (with python3-numpy from install-deps.sh) before any other on PATH
PYTHON  ?= $(if $(wildcard /usr/bin/python3),/usr/bin/python3,python3)

# Random packing of base and bed: another prime > 10000 gives an independent realisation
# of the same scene (a replica), in its own folder; empty = the decks' default.
SEED    ?=
DEFAULT_SEED = 15485863
# Replicas of make replicas (the default seed's runs are the first)
SEEDS   ?= $(DEFAULT_SEED) 67867967 104395301

# runs/<scene>-<mode>[-<accuracy>][-seed<S>]/{base,bed}, .../theta<T>/flow, .../theta<T>/f<F>-G<G>-n<N>/vibrate
SCENE_BASE = $(RUNS)/$(SCENE)-$(MODE)$(if $(filter-out reference,$(ACCURACY)),-$(ACCURACY))
scene_dir_of = $(SCENE_BASE)$(if $(filter-out $(DEFAULT_SEED),$(1)),-seed$(1))
SCENE_DIR  = $(call scene_dir_of,$(SEED))
flow_dir   = $(SCENE_DIR)/theta$(1)/flow
case_dir   = $(SCENE_DIR)/theta$(1)/f$(2)-G$(GAMMA)-n$(NPHASE)
vib_stamp  = $(call case_dir,$(1),$(2))/vibrate/done.c$(CYCLES)
