# vibrochute: make-driven pipeline. Targets are files; a stamp marks each finished
# stage; nothing is done twice. One small .mk per stage under workflow/mk/.
#
#   make demo                     small vibrated chute, profiles and plots
#   make test                     the test suite (CTest)
#   make test-fast                unit and workflow tests only (no LIGGGHTS; about a minute)
#   make plots THETA=.. FREQ=..   figures of a case (after make run)
#   make run THETA=24 FREQ=0.1 GAMMA=0.5 MODE=particles SCENE=paper CYCLES=20 NP=2
#   make sweep THETAS="19 24" FREQS="0.1 0.2 1 10"
#   make run ... CYCLES=auto      vibrate until steady, then sample SAMPLE_TIME t0
#   make run ... ACCURACY=fast    contact stiffness / time step preset (workflow/presets)
#   make campaign SCENE=paper     the sweep, all figures, the study's findings checked
#   make findings                 findings.md of the sweep's finished cases (SPEC.md 8)
#   make reproduction SCENE=paper the campaign and docs/reproduction.md (study vs ours)
#   make prune-dumps THETAS=.. FREQS=..   delete the dumps of post-processed stages
#   make replicas SEEDS="..."     the campaign per independent packing, findings side by side
#   make calibrate CAL_THETAS="22 23 24 25"   steady inertial branch phi_c, b (NV flows)
#   make bench-liggghts / bench-post   throughput benchmarks (not part of make test)
#   make bench-accuracy           speed against error (long; docs/measured/accuracy.md)
#   make bench-options            what the decks' options cost (docs/measured/option-costs.md)
#
# The launcher is a variable: MPIRUN="srun" on a cluster.
.DEFAULT_GOAL := help
SHELL := /bin/bash

include workflow/mk/config.mk
include workflow/mk/deps.mk
include workflow/mk/build.mk
include workflow/mk/stages.mk
include workflow/mk/post.mk
include workflow/mk/plots.mk
include workflow/mk/run.mk
include workflow/mk/calibrate.mk
include workflow/mk/findings.mk
include workflow/mk/demo.mk
include workflow/mk/test.mk
include workflow/mk/bench.mk

.PHONY: help
help:
	@sed -n '/^# vibrochute/,/^[^#]/p' Makefile | grep '^#' | sed 's/^# \{0,1\}//'
