# Post-processing of each stage that dumps (flow = NV control, vibrate): profiles.csv
# and its summary profiles.json, by chutepost, from the stage's meta.json and dumps.
define profiles_rule
$(1)/profiles.csv: $(2) $$(CHUTEPOST)
	$$(CHUTEPOST) profiles --run $(1) -o $$@
endef

$(foreach t,$(ALL_THETAS),$(eval $(call profiles_rule,$(call flow_dir,$(t)),$(call flow_dir,$(t))/done)))
$(foreach t,$(ALL_THETAS),$(foreach f,$(ALL_FREQS),$(eval \
  $(call profiles_rule,$(call case_dir,$(t),$(f))/vibrate,$(call vib_stamp,$(t),$(f))))))

profiles_of = $(call flow_dir,$(1))/profiles.csv $(call case_dir,$(1),$(2))/vibrate/profiles.csv
