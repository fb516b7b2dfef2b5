# Benchmarks (not part of make test).
.PHONY: bench-liggghts
# Throughput of the decks on the paper scene at 1 and 2 ranks (atom-steps/s from the
# LIGGGHTS loop time), from a developed state of the paper scene's flow stage.
bench-liggghts: deps
	$(PYTHON) workflow/bench_liggghts.py --runs $(RUNS) --scene $(SCENE) --theta $(THETA)

.PHONY: bench-post
# chutepost on >= 1 GB of paper-scene dumps (generated once under RUNS/bench-post).
bench-post: deps $(CHUTEPOST)
	$(PYTHON) workflow/bench_post.py --runs $(RUNS) --mpirun "$(MPIRUN)"

.PHONY: bench-accuracy
# Speed against error (long: about an hour on the smoke scene): every knob that buys speed
# against the study's contacts, written to docs/measured/accuracy.md with its figures.
BENCH_KNOBS ?= soften,dt,domain,preset
bench-accuracy: deps $(CHUTEPOST)
	$(PYTHON) workflow/bench_accuracy.py --runs $(RUNS)/bench-accuracy --scene smoke \
	  --mpirun "$(MPIRUN)" --chutepost $(CHUTEPOST) --knobs $(BENCH_KNOBS)

.PHONY: bench-options
# What the decks' options cost, from a flowing state of the scene's 24 degree flow stage.
OPTIONS_STATE ?= $(call flow_dir,24)/final.restart
bench-options: deps
	$(PYTHON) workflow/bench_options.py --state $(OPTIONS_STATE) --scene $(SCENE) --np $(NP)
