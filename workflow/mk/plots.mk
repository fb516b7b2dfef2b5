# Figures of a case (gnuplot, PNG): velocity and volume fraction, stresses and stress
# ratio, momentum balance, bulk series; the NV control drawn in each profile panel.
PLOT_SCRIPT = workflow/plots/profiles.gp

define plot_rule
$(call case_dir,$(1),$(2))/vibrate/plots/velocity_phi.png: $(call profiles_of,$(1),$(2)) $(PLOT_SCRIPT) | deps
	gnuplot -e "dir='$(call case_dir,$(1),$(2))/vibrate'; nv='$(call flow_dir,$(1))'; \
	  nphase=$(NPHASE); title='$(SCENE) scene, $(MODE), theta = $(1) deg, f = $(2) / t0, Gamma = $(GAMMA) g'" $(PLOT_SCRIPT)
	@echo "figures: $$(@D)/"
endef
$(foreach t,$(ALL_THETAS),$(foreach f,$(ALL_FREQS),$(eval $(call plot_rule,$(t),$(f)))))

plots_of = $(call case_dir,$(1),$(2))/vibrate/plots/velocity_phi.png

.PHONY: plots
plots: $(call plots_of,$(THETA),$(FREQ))
