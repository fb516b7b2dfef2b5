# One case (make run) or the matrix of cases (make sweep), each with its NV control.
RUN_TARGETS   = $(call profiles_of,$(THETA),$(FREQ))
SWEEP_TARGETS = $(foreach t,$(THETAS),$(foreach f,$(FREQS),$(call profiles_of,$(t),$(f))))

.PHONY: run sweep
run: $(RUN_TARGETS)
	@echo "case ready: $(call case_dir,$(THETA),$(FREQ))/vibrate/{profiles,balance,bulk}.csv (NV control: $(call flow_dir,$(THETA))/)"

# The stages alone, without post-processing.
.PHONY: simulate
simulate: $(call flow_dir,$(THETA))/done $(call vib_stamp,$(THETA),$(FREQ))

sweep: $(SWEEP_TARGETS)
	@echo "sweep ready under $(SCENE_DIR)"

# The shared states alone: base, bed, and the NV flow of every angle in THETAS.
.PHONY: base bed flow
base: $(SCENE_DIR)/base/done
bed: $(SCENE_DIR)/bed/done
flow: $(foreach t,$(THETAS),$(call flow_dir,$(t))/done)
