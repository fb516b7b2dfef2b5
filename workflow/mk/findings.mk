# The study's findings (SPEC.md 8) checked against the sweep THETAS x FREQS:
# SCENE_DIR/findings.md and findings.csv, written by workflow/findings.py from the
# post-processed cases (cheap: rewritten on every call, the runs are never redone).
# make campaign: the sweep, every case's figures, the per-angle figures and findings.
CAMPAIGN_PLOTS = $(foreach t,$(THETAS),$(foreach f,$(FREQS),$(call plots_of,$(t),$(f)))) \
                 $(foreach t,$(THETAS),$(SCENE_DIR)/theta$(t)/plots/velocity_by_frequency.png)

# The 24 degree findings start from a steady NV control: flow_check.py says whether it is.
FLOW_CHECKS = $(foreach t,$(filter 24,$(THETAS)),$(call flow_dir,$(t))/flow-check.json)
# (a flow whose dumps were pruned keeps its check, like its profiles: workflow/mk/post.mk)
define flow_check_rule
$(1)/flow-check.json: $(1)/done $(call post_tool,$(1))
	$$(PYTHON) workflow/flow_check.py $(1) --chutepost $$(CHUTEPOST) --no-fail
endef
$(foreach t,$(ALL_THETAS),$(eval $(call flow_check_rule,$(call flow_dir,$(t)))))

.PHONY: findings campaign
findings: $(SWEEP_TARGETS) $(FLOW_CHECKS)
	$(PYTHON) workflow/findings.py $(SCENE_DIR) --thetas "$(THETAS)" --freqs "$(FREQS)" \
	  --gamma $(GAMMA) --nphase $(NPHASE) --window-scatter $(WINDOW_SCATTER)

campaign: $(CAMPAIGN_PLOTS)
	@$(MAKE) --no-print-directory findings
	@echo "campaign: figures under $(SCENE_DIR)/theta*/, findings in $(SCENE_DIR)/findings.md"

# make replicas SEEDS="15485863 67867967 104395301": the campaign once per seed (independent
# random packings of base and bed), then the findings of all replicas side by side in
# RUNS/<scene>-<mode>-replicas.md. Each replica is its own make call, so -j runs them
# in parallel and an interrupted one resumes.
REPLICA_DIRS   = $(foreach s,$(SEEDS),$(call scene_dir_of,$(s)))
REPLICA_REPORT = $(SCENE_BASE)-replicas.md

.PHONY: replicas $(addprefix replica-,$(SEEDS))
$(addprefix replica-,$(SEEDS)): replica-%:
	@$(MAKE) --no-print-directory campaign SEED=$*

replicas: $(addprefix replica-,$(SEEDS))
	$(PYTHON) workflow/findings.py $(REPLICA_DIRS) --thetas "$(THETAS)" --freqs "$(FREQS)" \
	  --gamma $(GAMMA) --nphase $(NPHASE) --window-scatter $(WINDOW_SCATTER) --replicas $(REPLICA_REPORT)

# make reproduction: the campaign's report (docs/reproduction.md and docs/reproduction/ for
# the paper scene; SCENE_DIR/reproduction.md otherwise), from the runs' own outputs
# (workflow/reproduction.py); runs what is missing first, like campaign.
REPRO_OUT ?= $(if $(filter paper,$(SCENE)),docs/reproduction.md,$(SCENE_DIR)/reproduction.md)
# further options of workflow/reproduction.py, e.g. REPRO_ARGS="--other-start DIR"
REPRO_ARGS ?=
.PHONY: reproduction
reproduction: findings $(CAMPAIGN_PLOTS)
	$(PYTHON) workflow/reproduction.py $(SCENE_DIR) --scene $(SCENE) --mode $(MODE) --thetas "$(THETAS)" --freqs "$(FREQS)" \
	  --gamma $(GAMMA) --nphase $(NPHASE) --window-scatter $(WINDOW_SCATTER) $(REPRO_ARGS) --out $(REPRO_OUT)
