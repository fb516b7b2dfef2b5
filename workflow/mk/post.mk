# Post-processing of each stage that dumps (flow = NV control, vibrate), by chutepost:
# profiles.csv (+ profiles.json, and the bulk series bulk.csv, bulk-cycle.csv, whose
# errors come from the same blocks), then balance.csv and flowcurve.csv (+ _master.csv,
# .json) from the profiles;
# network.csv (+ _depth, _hist, _segments) from the contact dumps.
# With CYCLES=auto a vibrated case averages only its steady cycles (steady.json), in its
# profiles and its networks alike.
FROM_STEADY = $(if $(filter auto,$(CYCLES)),--from-steady $(1)/steady.json)
# A stage whose dumps were pruned (make prune-dumps) keeps its profiles and networks
# when chutepost changes: there is nothing left to post-process.
post_tool = $(if $(wildcard $(1)/dumps/PRUNED.txt),| $$(CHUTEPOST),$$(CHUTEPOST))
define post_rules
$(1)/profiles.csv: $(2) $(call post_tool,$(1))
	$$(CHUTEPOST) profiles --run $(1) -o $$@ $(3)
$(1)/balance.csv: $(1)/profiles.csv $$(CHUTEPOST)
	$$(CHUTEPOST) balance $$< -o $$@
$(1)/flowcurve.csv: $(1)/profiles.csv $$(CHUTEPOST)
	$$(CHUTEPOST) flowcurve $$< -o $$@ $$(FLOWCURVE_ARGS)
$(1)/network.csv: $(2) $(call post_tool,$(1))
	$$(CHUTEPOST) network --run $(1) -o $$@ $(3)
endef

$(foreach t,$(ALL_THETAS),$(eval $(call post_rules,$(call flow_dir,$(t)),$(call flow_dir,$(t))/done)))
$(foreach t,$(ALL_THETAS),$(foreach f,$(ALL_FREQS),$(eval \
  $(call post_rules,$(call case_dir,$(t),$(f))/vibrate,$(call vib_stamp,$(t),$(f)),$(call FROM_STEADY,$(call case_dir,$(t),$(f))/vibrate)))))

profiles_of = $(foreach d,$(call flow_dir,$(1)) $(call case_dir,$(1),$(2))/vibrate,$(d)/balance.csv $(d)/flowcurve.csv) \
              $(call case_dir,$(1),$(2))/vibrate/network.csv

# make prune-dumps: delete the dumps of the sweep's finished stages (NV controls and
# cases of THETAS x FREQS) once their profiles and networks exist (workflow/prune_dumps.py;
# PRUNE_ARGS=--dry-run lists what would go).
PRUNE_ARGS ?=
.PHONY: prune-dumps
prune-dumps:
	-$(PYTHON) workflow/prune_dumps.py $(PRUNE_ARGS) $(foreach t,$(THETAS),$(call flow_dir,$(t)) \
	  $(foreach f,$(FREQS),$(call case_dir,$(t),$(f))/vibrate))
