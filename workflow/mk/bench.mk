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
