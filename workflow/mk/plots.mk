# Figures of a case (gnuplot, PNG): velocity and volume fraction, stresses and stress
# ratio, momentum balance, bulk series (the NV control drawn in each profile panel);
# force networks at four phases and the distribution of f_n / <f_n>; flow curves.
PLOT_SCRIPT = workflow/plots/profiles.gp
NETWORK_PLOT = workflow/plots/network.gp
FLOW_PLOT = workflow/plots/flowcurve.gp
# base length for the network pictures
LX = $(shell awk '$$1 == "Lx" {print $$2}' workflow/scenes/$(SCENE).vars)

define plot_rule
$(call case_dir,$(1),$(2))/vibrate/plots/velocity_phi.png: $(call profiles_of,$(1),$(2)) $(PLOT_SCRIPT) $(NETWORK_PLOT) $(FLOW_PLOT) | deps
	gnuplot -e "dir='$(call case_dir,$(1),$(2))/vibrate'; nv='$(call flow_dir,$(1))'; \
	  nphase=$(NPHASE); title='$(SCENE) scene, $(MODE), theta = $(1) deg, f = $(2) / t0, Gamma = $(GAMMA) g'" $(PLOT_SCRIPT)
	gnuplot -e "dir='$(call case_dir,$(1),$(2))/vibrate'; nphase=$(NPHASE); lx=$(LX); \
	  title='$(SCENE) scene, theta = $(1) deg, f = $(2) / t0'" $(NETWORK_PLOT)
	gnuplot -e "dir='$(call case_dir,$(1),$(2))/vibrate'; nv='$(call flow_dir,$(1))'; nphase=$(NPHASE); \
	  title='theta = $(1) deg, f = $(2) / t0'" $(FLOW_PLOT)
	@echo "figures: $$(@D)/"
endef
$(foreach t,$(ALL_THETAS),$(foreach f,$(ALL_FREQS),$(eval $(call plot_rule,$(t),$(f)))))

plots_of = $(call case_dir,$(1),$(2))/vibrate/plots/velocity_phi.png

.PHONY: plots
plots: $(call plots_of,$(THETA),$(FREQ))

# One angle, all FREQS (study figure 3): RUNS/SCENE-MODE/thetaT/plots/velocity_by_frequency.png
ANGLE_PLOT = workflow/plots/angle.gp
define angle_rule
$(SCENE_DIR)/theta$(1)/plots/velocity_by_frequency.png: $(foreach f,$(FREQS),$(call profiles_of,$(1),$(f))) $(ANGLE_PLOT) | deps
	@mkdir -p $$(@D)
	gnuplot -e "cases='$(foreach f,$(FREQS),$(call case_dir,$(1),$(f))/vibrate)'; labels='$(foreach f,$(FREQS),f=$(f))'; \
	  nv='$(call flow_dir,$(1))'; nphase=$(NPHASE); out='$$@'; \
	  title='$(SCENE) scene, theta = $(1) deg, Gamma = $(GAMMA) g: u_x at T/2'" $(ANGLE_PLOT)
	@echo "figure: $$@"
endef
$(foreach t,$(ALL_THETAS),$(eval $(call angle_rule,$(t))))

.PHONY: plots-angle
plots-angle: $(SCENE_DIR)/theta$(THETA)/plots/velocity_by_frequency.png
