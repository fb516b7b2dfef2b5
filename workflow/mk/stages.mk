# The four LIGGGHTS stages (decks/in.*), run by workflow/stage.py, which validates the
# parameters, resumes from the newest restart, shows progress and writes meta.json.
STAGE      = $(PYTHON) workflow/stage.py
STAGE_ARGS = --scene $(SCENE) --accuracy $(ACCURACY) --mpirun "$(MPIRUN)" --var mode=$(MODE) \
             $(if $(SEED),--var seed=$(SEED)) $(addprefix --var ,$(VARS))
# mode mesh has no base stage: the bed stage makes the box and the plane.
BED_UPSTREAM = $(if $(filter mesh,$(MODE)),,$(SCENE_DIR)/base/done)

# A case is checked whole before its first stage runs (workflow/check_case.py): every
# stage not yet done, with the parameters it will run with, through the decks' own
# checks, so that a bad FREQ, THETA or VARS is refused before hours of base, bed and flow.
# The angles and frequencies the goals ask for: THETA and FREQ, and THETAS and FREQS for
# the sweep-wide goals; vibrate stages only for goals that vibrate.
SWEEP_GOALS  = sweep campaign findings reproduction replicas flow flow-check
VIB_GOALS    = simulate run plots sweep campaign findings reproduction replicas
CHECK_THETAS = $(sort $(THETA) $(if $(filter $(SWEEP_GOALS),$(MAKECMDGOALS)),$(THETAS)))
CHECK_FREQS  = $(if $(filter $(VIB_GOALS),$(MAKECMDGOALS)),$(sort $(FREQ) $(if $(vib_from_other_n),,$(vib_from_f)) \
                 $(if $(filter $(SWEEP_GOALS),$(MAKECMDGOALS)),$(FREQS))))
CHECK_ARGS = $(if $(wildcard $(SCENE_DIR)/base/done)$(filter mesh,$(MODE)),,--stage base) \
  $(if $(wildcard $(SCENE_DIR)/bed/done),,--stage bed) \
  $(foreach t,$(CHECK_THETAS),$(if $(wildcard $(call flow_dir,$(t))/done),,--flow $(t))) \
  $(foreach f,$(CHECK_FREQS),$(if $(wildcard $(call vib_stamp,$(THETA),$(f))),,--vibrate $(f))) \
  $(if $(VIB_FROM),--vib-from '$(VIB_FROM)') \
  $(if $(vib_from_other_n),$(foreach t,$(VIB_THETAS),$(if $(strip $(foreach f,$(VIB_FREQS),\
    $(if $(wildcard $(call vib_stamp,$(t),$(f))),,$(f)))),--neighbour $(t)=$(call neighbour_stamp,$(t)))))
# the cases the goals vibrate: THETA x FREQ for one case (simulate, run, plots), THETAS x
# FREQS for a sweep; a VIB_FROM=F-nN start needs its neighbour at each angle with a case
# still to run
ONE_CASE_GOALS = $(filter-out $(SWEEP_GOALS),$(VIB_GOALS))
VIB_THETAS = $(sort $(if $(filter $(ONE_CASE_GOALS),$(MAKECMDGOALS)),$(THETA)) \
               $(if $(filter $(VIB_GOALS),$(filter $(SWEEP_GOALS),$(MAKECMDGOALS))),$(THETAS)))
VIB_FREQS  = $(sort $(if $(filter $(ONE_CASE_GOALS),$(MAKECMDGOALS)),$(FREQ)) \
               $(if $(filter $(VIB_GOALS),$(filter $(SWEEP_GOALS),$(MAKECMDGOALS))),$(FREQS)))
.PHONY: case-check
case-check: | deps
	@$(PYTHON) workflow/check_case.py $(STAGE_ARGS) $(CHECK_ARGS) --theta $(THETA) --gamma $(GAMMA) \
	  --nphase $(NPHASE) $(if $(filter auto,$(CYCLES)),,--cycles $(CYCLES))

$(SCENE_DIR)/base/done: | deps case-check
	$(STAGE) base --dir $(@D) $(STAGE_ARGS) --stamp $@

$(SCENE_DIR)/bed/done: $(BED_UPSTREAM) | deps case-check
	$(STAGE) bed --dir $(@D) $(if $(BED_UPSTREAM),--upstream $(SCENE_DIR)/base) $(STAGE_ARGS) --stamp $@

# FLOW_TIME: NV flow duration in t0 (default: the scene's flow_time); FLOW_TIME=auto (the
# paper scene's default) runs each NV flow until workflow/flow_check.py calls it steady,
# from the scene's flow_time on, adding FLOW_CHUNK t0 at a time up to FLOW_MAX
# (workflow/auto_flow.py), before any case is vibrated from it.
FLOW_TIME  ?= $(if $(filter paper,$(SCENE)),auto)
FLOW_CHUNK ?= $(if $(filter paper,$(SCENE)),250,500)
FLOW_MAX   ?= 6000
FLOW_AUTO   = $(filter auto,$(FLOW_TIME))
FLOW_RUNNER = $(if $(FLOW_AUTO),$(PYTHON) workflow/auto_flow.py --chutepost $(CHUTEPOST) \
  --chunk $(FLOW_CHUNK) --max $(FLOW_MAX),$(STAGE) flow)
FLOW_TIME_ARG = $(if $(FLOW_AUTO),,$(if $(FLOW_TIME),--var flow_time=$(FLOW_TIME)))
# FLOW_INIT: how an NV flow starts: rest, bagnold (u_x = u_s (1 - (1 - z/H)^1.5), u_s =
# FLOW_US or estimated from the scene's measured rheology) or the profiles.csv of an
# earlier run at the same angle (workflow/vibrochute/warm_start.py); default the scene's
# (flow_init@THETA: the paper scene's 24 degree flow starts from its steady profile),
# else rest. Part of the flow's identity.
FLOW_INIT ?=
FLOW_US   ?=
FLOW_INIT_ARG = $(if $(FLOW_INIT),--var flow_init=$(FLOW_INIT)) $(if $(FLOW_US),--var flow_init_us=$(FLOW_US))

# A FLOW_TIME=auto flow (a CYCLES=auto case) is judged again when chutepost changes, but
# not once its dumps are pruned (make prune-dumps, or a stage that travelled without them:
# pack_state.py): nothing is left to judge, and its results stand.
judged_by_tool = $(if $(wildcard $(1)/dumps/PRUNED.txt),,$$(CHUTEPOST))

define flow_rule
$(call flow_dir,$(1))/done: $(SCENE_DIR)/bed/done $(if $(FLOW_AUTO),$(call judged_by_tool,$(call flow_dir,$(1)))) | deps case-check
	$$(FLOW_RUNNER) --dir $$(@D) --upstream $(SCENE_DIR)/bed $$(STAGE_ARGS) $$(FLOW_TIME_ARG) $$(FLOW_INIT_ARG) \
	  --var theta=$(1) --stamp $$@
endef

# Continue finished NV flows (THETAS) to a longer FLOW_TIME in t0, e.g. when a flow was
# not yet steady: stage.py moves the old NV dumps aside and refuses when vibrated cases
# already started from the present state (docs/pipeline.md "Default flow duration").
.PHONY: extend-flow
extend-flow: | deps
	$(if $(filter-out auto,$(FLOW_TIME)),,$(error extend-flow needs FLOW_TIME=<t0>, longer than the flows ran))
	$(foreach t,$(THETAS),$(STAGE) flow --dir $(call flow_dir,$(t)) --upstream $(SCENE_DIR)/bed \
	  $(STAGE_ARGS) --var theta=$(t) --var flow_time=$(FLOW_TIME) --extend \
	  --stamp $(call flow_dir,$(t))/done &&) true

# Is each NV flow of THETAS steady over its NV sample window? (workflow/flow_check.py:
# STAGE/flow-check.md and .json; make stops at the first that is not.)
.PHONY: flow-check
flow-check: $(foreach t,$(THETAS),$(call flow_dir,$(t))/done) $(CHUTEPOST)
	$(foreach t,$(THETAS),$(PYTHON) workflow/flow_check.py $(call flow_dir,$(t)) --chutepost $(CHUTEPOST) &&) true

# CYCLES=auto: chunks until SAMPLE_TIME t0 have run since the steady window began (the
# window counts; workflow/auto_cycles.py); all
# durations in t0 (empty: the scene's vib_chunk_time, vib_sample_time, vib_max_time,
# steady_block_time, steady_min_time; docs/pipeline.md "Durations in t0").
CHUNK_TIME  ?=
SAMPLE_TIME ?=
MAX_TIME    ?=
BLOCK_TIME  ?=
MIN_TIME    ?=
# further options of chutepost steady, e.g. STEADY_ARGS="--rel-tol 1e-3" (docs/chutepost.md)
STEADY_ARGS   ?=
AUTO_TIMES = $(if $(CHUNK_TIME),--chunk-time $(CHUNK_TIME)) $(if $(SAMPLE_TIME),--sample-time $(SAMPLE_TIME)) \
  $(if $(MAX_TIME),--max-time $(MAX_TIME)) $(if $(BLOCK_TIME),--block-time $(BLOCK_TIME)) \
  $(if $(MIN_TIME),--min-time $(MIN_TIME))
VIB_RUNNER = $(if $(filter auto,$(CYCLES)),$(PYTHON) workflow/auto_cycles.py --chutepost $(CHUTEPOST) \
  $(AUTO_TIMES) --steady-args="$(STEADY_ARGS)",$(STAGE) vibrate)
VIB_CYCLES = $(if $(filter auto,$(CYCLES)),,--var cycles=$(CYCLES))

# VIB_FROM=F: the cases of other frequencies start from the final state of the case at
# frequency F (same angle, same CYCLES) instead of the NV flow, for a shorter transient
# where no hysteresis is expected (docs/pipeline.md "Warm starts"); VIB_FROM=F-nN: from
# the case at F binned in N phases, e.g. NPHASE=40 VIB_FROM=0.1-n8 continues the 8-phase
# case's steady state at f = 0.1 (a case at another phase resolution: run that case
# first, with NPHASE=N). Part of a case's identity (vib_from; nv from the NV flow).
VIB_FROM ?=
# (check_case.py refuses a VIB_FROM of another form, and a neighbour at another NPHASE
# not yet run, before any stage; vib_from_id: F where N is this call's NPHASE)
vib_from_f     = $(firstword $(subst -n, ,$(VIB_FROM)))
vib_from_n     = $(or $(word 2,$(subst -n, ,$(VIB_FROM))),$(NPHASE))
vib_from_other_n = $(and $(VIB_FROM),$(filter-out $(NPHASE),$(vib_from_n)))
vib_from_id    = $(vib_from_f)$(if $(vib_from_other_n),-n$(vib_from_n))
from_neighbour = $(and $(VIB_FROM),$(filter-out $(vib_from_f)-n$(vib_from_n),$(2)-n$(NPHASE)))
neighbour_dir  = $(SCENE_DIR)/theta$(1)/f$(vib_from_f)-G$(GAMMA)-n$(vib_from_n)/vibrate
neighbour_stamp = $(call neighbour_dir,$(1))/done.c$(CYCLES)
vib_upstream   = $(if $(call from_neighbour,$(1),$(2)),$(call neighbour_dir,$(1)),$(call flow_dir,$(1)))
vib_upstream_done = $(if $(call from_neighbour,$(1),$(2)),$(call neighbour_stamp,$(1)),$(call flow_dir,$(1))/done)

auto_tool = $(if $(filter auto,$(CYCLES)),$(call judged_by_tool,$(1)))

define vibrate_rule
$(call vib_stamp,$(1),$(2)): $(call vib_upstream_done,$(1),$(2)) $(call auto_tool,$(call case_dir,$(1),$(2))/vibrate) | deps case-check
	$$(VIB_RUNNER) --dir $$(@D) --upstream $(call vib_upstream,$(1),$(2)) $$(STAGE_ARGS) \
	  --var theta=$(1) --var freq=$(2) --var Gamma=$(GAMMA) --var nphase=$(NPHASE) \
	  --var vib_from=$(if $(call from_neighbour,$(1),$(2)),$(vib_from_id),nv) $$(VIB_CYCLES) --stamp $$@
endef

# the case VIB_FROM names at another phase resolution has no rule here (NPHASE is one per
# make call): missing, it is an error that says how to make it (check_case.py's, which
# case-check gives before any stage for THETA; this one for the other angles of a sweep)
define neighbour_missing_rule
$(call neighbour_stamp,$(1)):
	@$$(PYTHON) workflow/check_case.py --vib-from '$$(VIB_FROM)' --gamma $$(GAMMA) --neighbour $(1)=$$@
endef
ifneq ($(vib_from_other_n),)
$(foreach t,$(sort $(THETA) $(THETAS)),$(eval $(call neighbour_missing_rule,$(t))))
endif

ALL_THETAS := $(sort $(THETA) $(THETAS) $(CAL_THETAS))
ALL_FREQS  := $(sort $(FREQ) $(FREQS) $(vib_from_f))
$(foreach t,$(ALL_THETAS),$(eval $(call flow_rule,$(t))))
$(foreach t,$(ALL_THETAS),$(foreach f,$(ALL_FREQS),$(eval $(call vibrate_rule,$(t),$(f)))))
