# The four LIGGGHTS stages (decks/in.*), run by workflow/stage.py, which validates the
# parameters, resumes from the newest restart, shows progress and writes meta.json.
STAGE      = $(PYTHON) workflow/stage.py
STAGE_ARGS = --scene $(SCENE) --mpirun "$(MPIRUN)" --var mode=$(MODE) \
             $(addprefix --var ,$(VARS))
# mode mesh has no base stage: the bed stage makes the box and the plane.
BED_UPSTREAM = $(if $(filter mesh,$(MODE)),,$(SCENE_DIR)/base/done)

$(SCENE_DIR)/base/done: | deps
	$(STAGE) base --dir $(@D) $(STAGE_ARGS) --stamp $@

$(SCENE_DIR)/bed/done: $(BED_UPSTREAM) | deps
	$(STAGE) bed --dir $(@D) $(if $(BED_UPSTREAM),--upstream $(SCENE_DIR)/base) $(STAGE_ARGS) --stamp $@

define flow_rule
$(call flow_dir,$(1))/done: $(SCENE_DIR)/bed/done | deps
	$$(STAGE) flow --dir $$(@D) --upstream $(SCENE_DIR)/bed $$(STAGE_ARGS) --var theta=$(1) --stamp $$@
endef

define vibrate_rule
$(call vib_stamp,$(1),$(2)): $(call flow_dir,$(1))/done | deps
	$$(STAGE) vibrate --dir $$(@D) --upstream $(call flow_dir,$(1)) $$(STAGE_ARGS) \
	  --var theta=$(1) --var freq=$(2) --var Gamma=$(GAMMA) --var nphase=$(NPHASE) \
	  --var cycles=$(CYCLES) --stamp $$@
endef

ALL_THETAS := $(sort $(THETA) $(THETAS))
ALL_FREQS  := $(sort $(FREQ) $(FREQS))
$(foreach t,$(ALL_THETAS),$(eval $(call flow_rule,$(t))))
$(foreach t,$(ALL_THETAS),$(foreach f,$(ALL_FREQS),$(eval $(call vibrate_rule,$(t),$(f)))))
