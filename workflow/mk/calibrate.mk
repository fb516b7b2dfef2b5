# Steady rheology of the scene's own contacts: the inertial branch phi = phi_c - b I of
# the flow curve (SPEC.md 7), fitted to the NV flows at the angles CAL_THETAS. One
# steady chute flow has nearly one inertial number at every depth (mu(I) = tan theta),
# so the line needs several angles. Writes RUNS/SCENE-MODE/calibration/flowcurve.json
# ("inertial_fit": phi_c, b and their standard errors); pass them to the flow curves
# with FLOWCURVE_ARGS="--phi-c .. --b ..".
CAL_DIR      = $(SCENE_DIR)/calibration
CAL_PROFILES = $(foreach t,$(CAL_THETAS),$(call flow_dir,$(t))/profiles.csv)

$(CAL_DIR)/flowcurve.json: $(CAL_PROFILES) $(CHUTEPOST)
	@mkdir -p $(@D)
	$(CHUTEPOST) flowcurve $(firstword $(CAL_PROFILES)) -o $(CAL_DIR)/flowcurve.csv \
	  --fit-inertial $(addprefix --calibrate ,$(CAL_PROFILES))

.PHONY: calibrate
calibrate: $(CAL_DIR)/flowcurve.json
	@echo "inertial-branch calibration: $< (NV flows at $(CAL_THETAS) deg)"

# The master-curve constants of SPEC.md 7 themselves (phi_c, a_QS, a_int, b) for the
# scene's contacts, from constant-volume simple shear (workflow/master_curve.py; Debian's
# LAMMPS, decks/in.shear.lammps): RUNS/master-curve/master-curve.md/.json/.png. Cheap to
# call again: finished (phi, rate) points are kept, only the fit is redone.
# MC_ARGS="--phis '...' --rates '...' --extra 'phi:rate ...'" changes the campaign.
MC_DIR  = $(RUNS)/master-curve
MC_ARGS ?=
.PHONY: master-curve
master-curve: | deps
	$(PYTHON) workflow/master_curve.py --out $(MC_DIR) $(MC_ARGS)
