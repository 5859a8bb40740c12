# One command each: `make study` (set up + default sweep + figures), `make test` (set up + tests).
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
CORES   ?= 2

.PHONY: three-d three-d-flux finite-size-letter claims letter letter-report thickness sensitivity sensitivity-status sensitivity-report finite-size finite-size-long finite-size-report finite-size-flux flux-law flux-law-report field-site
.PHONY: setup test test-fast test-slurm study onset variants seeds variants-table claim7 statistics statistics-report statistics-status report bench bench-flux-0.02 clean help

help:
	@echo "make study   set up, run the default sweep (about 3 min on 2 cores), draw the figures"
	@echo "make test    set up and run the test suite (about 6 min)"
	@echo "make test-fast  the tests not marked slow (under a minute)"
	@echo "make test-slurm  start a one-node SLURM (apt-get, root), run the slurm profile tests (about 4 min: the tiny sweep and one run on 2 ranks), stop it"
	@echo "make onset   the study of docs/results.md in studies/onset (1 h on 2 cores before the plugin, 6-10x less now)"
	@echo "make variants  the variant studies of config/variants/ in studies/ and their comparison"
	@echo "make seeds   seeds 2 and 3 across the onset of three variants (config/seeds/), then the variants table"
	@echo "make claim7  claim 7: the reference and the scaled-grain studies and docs/claim7.md (about 25 min on 2 cores)"
	@echo "make statistics  the onset statistics of config/statistics/ (CPU hours; resumable, records committed), then docs/statistics/"
	@echo "make statistics-report  docs/onset_statistics.csv and docs/statistics/ from the records so far (one to two minutes)"
	@echo "make statistics-status  how many records each statistics study has of its plan"
	@echo "make sensitivity  the onset's sensitivity to each model choice (config/sensitivity/; adaptive searches, resumable, records committed)"
	@echo "make sensitivity-status  where each search of config/sensitivity/ stands"
	@echo "make sensitivity-report  docs/sensitivity.md, .csv and the tornado figure from the records so far"
	@echo "make letter  the letter's Fig. 3 at T_letter = 0.2 D: the flux law and the settle times (config/letter/; the onsets: make thickness)"
	@echo "make finite-size-letter  the onsets at T = 0.2 D in boxes of 500 and 1000 D (config/finite_size_letter/)"
	@echo "make claims  the opening table of docs/results.md (the letter's claims, the field, ours) from the reports"
	@echo "make letter-report  docs/letter.md and .csv: the letter's numbers beside ours at T = 0.2 D"
	@echo "make thickness  the system thickness from every start: saltating, perturb, lift at T = 0.125 - 2 D, T_letter (config/sensitivity_thickness/)"
	@echo "make finite-size  the onset searches at box widths 125, 500 and 1000 D (config/finite_size/; on the defaults docs/model.md decides)"
	@echo "make finite-size-long  the fixed designs: the saltating state's long caps (100 s at 250 D, 30 s at 1000 D: config/finite_size/long_L*.yaml), starts from rest capped at 30 s (long_rest_L1000.yaml, long_rest_edge_L1000.yaml) and the decay below the threshold (below_L*.yaml)"
	@echo "make finite-size-report  docs/finite_size.md, .csv and figure from the records so far"
	@echo "make finite-size-flux  docs/finite_size_flux.md: the survivors' flux over windows of their runs near the edge (needs the runs' HDF5 files)"
	@echo "make flux-law  the saturated flux with seeds at ten theta, the bed-depletion check and claim 7 in other units (config/flux_law/)"
	@echo "make flux-law-report  docs/flux_law.md, .csv and figures (claims 4-7, the field site) from the flux records so far"
	@echo "make field-site  the model at the Oceano field site's grain size (0.40 mm, real air): flux records and its impact threshold (config/field_site/)"
	@echo "make report  the browsable Snakemake report of the last study: results/report.html"
	@echo "make bench   the benchmarks of docs/benchmarks/ (about 2 h on 2 cores; the flux accuracy one is most of it)"
	@echo "make bench-flux-0.02  the 1 % flux comparison at theta = 0.02 (60-100 seeds of 10 s per setting, about 16 core-hours; resumes from its committed records)"
	@echo "make three-d  the 3D onset searches (issue 40: which thickness a 2D slice stands for; config/three_d/)"
	@echo "make setup   only create .venv and install the project"

$(BIN)/saltation: pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e ".[dev,slurm]"
	@touch $@

# the LAMMPS plugin (plugins/contact/, C++, CMake); if it cannot be built, one line says how
# to go on (pair_backend=granular) and the set-up continues
PLUGIN := plugins/contact/lib/saltation_contact.so
$(PLUGIN): $(BIN)/saltation $(wildcard plugins/contact/*.cpp plugins/contact/*.h plugins/contact/CMakeLists.txt)
	-$(BIN)/python -m saltation.plugins.contact_plugin

setup: $(BIN)/saltation $(PLUGIN)

test: setup
	$(BIN)/python -m pytest -q

# the edit-test loop: everything but the tests marked slow (under a minute)
test-fast: setup
	$(BIN)/python -m pytest -q -m "not slow and not slurm"

test-slurm: setup
	bash tests/slurm/start_slurm.sh
	SALTATION_REQUIRE_SLURM=1 $(BIN)/python -m pytest -q -m slurm; rc=$$?; \
		bash tests/slurm/stop_slurm.sh; exit $$rc

study: setup
	$(BIN)/snakemake --cores $(CORES) --workflow-profile workflow/profiles/default
	@echo "Figures: results/figures/  Table: results/summary.csv"

onset: setup
	$(BIN)/snakemake --directory studies/onset --configfile config/onset.yaml \
		--workflow-profile workflow/profiles/default

# the onset statistics (issue 12): every study of config/statistics/ (only the runs that have
# no record in studies/statistics/NAME/records/), then the report from all records so far
STATISTICS ?= $(basename $(notdir $(wildcard config/statistics/*.yaml)))
statistics: setup
	status=0; for s in $(STATISTICS); do \
		$(BIN)/snakemake records --directory studies/statistics/$$s \
			--configfile config/statistics/$$s.yaml --workflow-profile workflow/profiles/default \
			|| status=1; done; \
	$(MAKE) statistics-report || status=1; exit $$status

# the sensitivity of the onset (issue 24): one adaptive onset search per config of
# config/sensitivity/ (analysis/survival/onset_search.py), two at once (one per core), in the order
# below (the two choices that may change the defaults first); each resumes from its
# committed records in studies/sensitivity/NAME/records/
SENSITIVITY ?= contact_time_2.0e-5 grain_stress_moving contact_time_1.0e-4 contact_time_1.0e-5 \
	restitution_0.2 restitution_0.6 restitution_wall_0.05 restitution_wall_0.37 \
	drag_law_schiller_naumann system_thickness_0.125 system_thickness_0.25 \
	system_thickness_0.5 system_thickness_2.0 diameter_spread_0.0 diameter_spread_0.3 \
	n_grains_1000 n_released_0 n_released_40
# and then the saltating state's searches of config/sensitivity_saltating/ (item 4: the
# defaults' saltating state made as the others', at theta = 0.03)
SENSITIVITY_SALTATING ?= defaults restitution_0.2 restitution_0.6 grain_stress_moving
# and the combination of the choices that raise the onset (config/sensitivity_combination/)
SENSITIVITY_COMBINATION ?= toward_the_letter
sensitivity: setup
	( printf 'config/sensitivity/%s.yaml\n' $(SENSITIVITY); \
	  printf 'config/sensitivity_saltating/%s.yaml\n' $(SENSITIVITY_SALTATING); \
	  printf 'config/sensitivity_combination/%s.yaml\n' $(SENSITIVITY_COMBINATION) ) | \
		xargs -P $(CORES) -I{} $(BIN)/python -m saltation.analysis.survival.onset_search run {}
	$(MAKE) sensitivity-status sensitivity-report

sensitivity-status: setup
	@$(BIN)/python -m saltation.analysis.survival.onset_search status config/sensitivity*/*.yaml

# docs/sensitivity.md, docs/sensitivity.csv and the tornado figure from the records so far
sensitivity-report: setup
	$(BIN)/python -m saltation.analysis.reports.sensitivity config/sensitivity*/*.yaml

# the system thickness from every start (issue 38): the searches of
# config/sensitivity_thickness/ (the saltating state, the perturb and the lift scenes at
# T = 0.125 - 2 D; T_letter from rest), two at once, cheapest first; each resumes from its
# committed records in studies/sensitivity_thickness/NAME/records/
THICKNESS ?= rest_T0.2 saltating_T0.2 perturb_T0.2 lift_T0.2 saltating_T0.125 lift_T0.125 perturb_T0.125 saltating_T0.25 \
	lift_T0.25 perturb_T0.25 saltating_T0.5 lift_T0.5 perturb_T0.5 saltating_T2.0 lift_T2.0 \
	perturb_T2.0
thickness: setup
	printf 'config/sensitivity_thickness/%s.yaml\n' $(THICKNESS) | \
		xargs -P $(CORES) -I{} $(BIN)/python -m saltation.analysis.survival.onset_search run {}
	@$(BIN)/python -m saltation.analysis.survival.onset_search status config/sensitivity_thickness/*.yaml

# finite-size scaling (issue 25): the onset searches of config/finite_size/ (box widths
# 125, 500 and 1000 D, from rest and of the saltating state), two at once; to be run with
# the defaults the sensitivity study leaves (issue 24, item 2)
FINITE_SIZE ?= rest_L125 rest_L500 saltating_L125 saltating_L500 rest_L1000
finite-size: setup
	printf 'config/finite_size/%s.yaml\n' $(FINITE_SIZE) | \
		xargs -P $(CORES) -I{} $(BIN)/python -m saltation.analysis.survival.onset_search run {}
	@$(BIN)/python -m saltation.analysis.survival.onset_search status config/finite_size/*.yaml
	$(MAKE) finite-size-report

# the fixed designs (issue 25), one run per core: the saltating state's long caps (100 s at
# 250 D, 30 s at 1000 D) and the decay below the threshold at every width (10 s caps, theta
# 0.006 - 0.008), and starts from rest capped at 30 s at 1000 D (long_rest_L1000, and the
# lowest survivors at 0.010: long_rest_edge_L1000): make
# finite-size-long [LONG="long_L250 below_L500"]
LONG ?= below_L125 below_L250 below_L500 below_L1000 long_L250 long_L1000 long_rest_L1000 \
	long_rest_edge_L1000
finite-size-long: setup
	status=0; for s in $(LONG); do \
		$(BIN)/snakemake records --cores $(CORES) --directory studies/finite_size/$$s \
			--configfile config/finite_size/$$s.yaml --workflow-profile workflow/profiles/default \
			|| status=1; done; exit $$status

# is the survivors' flux steady by the cap? docs/finite_size_flux.md from the runs' HDF5 files
# near the edge (on the machine that ran the studies: the files are not committed)
FLUX_STUDIES ?= rest_L500 saltating_L500 rest_L1000 long_L1000 long_rest_L1000 long_rest_edge_L1000
finite-size-flux: setup
	$(BIN)/python -m saltation.analysis.reports.flux_windows $(addprefix studies/finite_size/,$(FLUX_STUDIES)) \
		--windows 0.5 2 5 7.5 10 15 20 25 30 --theta 0.01 0.011 0.012 --out docs/finite_size_flux.md

# docs/finite_size.md, .csv and figure from the records so far (and the 250 D references)
finite-size-report: setup
	$(BIN)/python -m saltation.analysis.reports.finite_size config/finite_size/*.yaml \
		config/finite_size_letter/*.yaml config/sensitivity_thickness/rest_T0.2.yaml \
		config/sensitivity_thickness/saltating_T0.2.yaml

# the flux law (issue 26): the saturated flux at ten theta and the bed-depletion check
# (config/flux_law/), flux records in studies/flux_law/NAME/records/; after issue 24's
# first step
FLUX_LAW ?= saturated depletion_N1000 depletion_N2000 scaled_d0.4
flux-law: setup
	status=0; for s in $(FLUX_LAW); do \
		$(BIN)/snakemake records --cores $(CORES) --directory studies/flux_law/$$s \
			--configfile config/flux_law/$$s.yaml --workflow-profile workflow/profiles/default \
			|| status=1; done; exit $$status

# docs/flux_law.md, .csv and figures from the flux records so far (claims 4-7)
flux-law-report: setup
	$(BIN)/python -m saltation.analysis.reports.flux_law

# the letter's Fig. 3 at T_letter = 0.2 D (issue 38, item 2; config/letter/): the flux law
# with 8 seeds at 8 theta up to 0.3 and the settle times below theta_c; the onsets of
# every start there are searches of `make thickness`; then docs/letter.md and .csv
LETTER ?= settle_T0.2 flux_T0.2
letter: setup
	status=0; for s in $(LETTER); do \
		$(BIN)/snakemake records --cores $(CORES) --directory studies/letter/$$s \
			--configfile config/letter/$$s.yaml --workflow-profile workflow/profiles/default \
			|| status=1; done; exit $$status

letter-report: setup
	$(BIN)/python -m saltation.analysis.reports.letter

# does a band at T_letter survive a larger box (issue 38, item 3): the onset searches of
# config/finite_size_letter/ (500 and 1000 D at T = 0.2 D, from rest and of the saltating
# state), two at once; each resumes from its committed records
FINITE_SIZE_LETTER ?= rest_T0.2_L500 saltating_T0.2_L500 rest_T0.2_L1000 saltating_T0.2_L1000
finite-size-letter: setup
	printf 'config/finite_size_letter/%s.yaml\n' $(FINITE_SIZE_LETTER) | \
		xargs -P $(CORES) -I{} $(BIN)/python -m saltation.analysis.survival.onset_search run {}
	@$(BIN)/python -m saltation.analysis.survival.onset_search status config/finite_size_letter/*.yaml

# which thickness a 2D slice stands for (issue 40, item 4): the 3D onset searches of
# config/three_d/ (L_x = 250 D, L_z = 2, 4, 8 D from rest, the saltating state at 4 D),
# two at once, narrowest first; each resumes from its committed records in
# studies/three_d/NAME/records/ (about 2 - 10 core-hours each: docs/benchmarks/three_d.md)
THREE_D ?= rest_Lz2 rest_Lz4 saltating_Lz4 rest_Lz8
three-d: setup
	printf 'config/three_d/%s.yaml\n' $(THREE_D) | \
		xargs -P $(CORES) -I{} $(BIN)/python -m saltation.analysis.survival.onset_search run {}
	@$(BIN)/python -m saltation.analysis.survival.onset_search status config/three_d/rest_*.yaml \
		config/three_d/saltating_*.yaml

# the saturated flux of the 3D bed at six theta (issue 40, item 4): flux records in
# studies/three_d/flux_Lz4/records/
three-d-flux: setup
	$(BIN)/snakemake records --cores $(CORES) --directory studies/three_d/flux_Lz4 \
		--configfile config/three_d/flux_Lz4.yaml --workflow-profile workflow/profiles/default

# docs/results.md's opening table, the answer first, from the generated reports
claims: setup
	$(BIN)/python -m saltation.analysis.reports.claims

# the model at Oceano's grain size (issue 26, item 3, config/field_site/): flux records at
# the site's winds and the saltating state's theta_50 there (the simulated impact threshold)
field-site: setup
	$(BIN)/snakemake records --cores $(CORES) --directory studies/field_site/oceano \
		--configfile config/field_site/oceano.yaml --workflow-profile workflow/profiles/default
	$(BIN)/python -m saltation.analysis.survival.onset_search run config/field_site/oceano_saltating.yaml \
		--cores $(CORES)

statistics-status: setup
	@$(BIN)/python -m saltation.analysis.reports.statistics --status config/statistics/*.yaml

# always rebuilt (a minute): its inputs are whatever records exist, and a fresh clone has
# no Snakemake metadata to notice a removed one
statistics-report: setup
	$(BIN)/snakemake -s workflow/statistics.smk --cores 1 --forcerun statistics \
		$(if $(POOL_MODELS),--config pool_models=true)

VARIANTS ?= $(basename $(notdir $(wildcard config/variants/*.yaml)))
variants: setup
	for v in $(VARIANTS); do \
		$(BIN)/snakemake --directory studies/$$v --configfile config/variants/$$v.yaml \
			--workflow-profile workflow/profiles/default || exit 1; done
	$(MAKE) variants-table

SEEDS ?= $(basename $(notdir $(wildcard config/seeds/*.yaml)))
seeds: setup
	for v in $(SEEDS); do \
		$(BIN)/snakemake --directory studies/seeds_$$v --configfile config/seeds/$$v.yaml \
			--workflow-profile workflow/profiles/default || exit 1; done
	$(BIN)/python -m saltation.analysis.run.compare --out docs/seeds.md --seeds \
		defaults=studies/onset,studies/seeds_defaults \
		restitution_0.2=studies/restitution_0.2,studies/seeds_restitution_0.2 \
		schiller_naumann=studies/schiller_naumann,studies/seeds_schiller_naumann

# the table and the figure of docs/variants.md from the variant studies present
variants-table: setup
	$(BIN)/python -m saltation.analysis.run.compare studies/onset $(addprefix studies/,$(VARIANTS)) \
		--out docs/variants.md --figure docs/figures/variants.png

claim7: setup
	for v in reference scaled; do \
		$(BIN)/snakemake --directory studies/claim7_$$v --configfile config/claim7/$$v.yaml \
			--workflow-profile workflow/profiles/default || exit 1; done
	$(BIN)/python -m saltation.analysis.run.compare --scaling studies/claim7_reference \
		studies/claim7_scaled --out docs/claim7.md --figure docs/figures/claim7.png

report: setup
	$(BIN)/snakemake --report results/report.html
	@echo "Report: results/report.html"

# the 1 % flux comparison at theta = 0.02, 10 s runs: the settings' means are independent,
# so the cheap ones get more seeds (seeds ~ scatter / sqrt(cost)): 100 seeds of the
# defaults and of dt_fraction 0.2, 60 of the reference and the rest (about 16 core-hours
# in all); finished runs are committed records, so it continues anywhere
FLUX02 = cd benchmarks && ../$(BIN)/python flux_accuracy.py --thetas 0.02 --duration 10 --cut 1.0 --jobs 2
bench-flux-0.02: setup
	$(FLUX02) --seeds $$(seq -s ' ' 61 100) --only "t_c 3e-5 s, dt_fraction 0.15" "t_c 3e-5 s, dt_fraction 0.2"
	$(FLUX02) --seeds $$(seq -s ' ' 1 60)

bench: setup
	cd benchmarks && ../$(BIN)/python overhead.py && ../$(BIN)/python accuracy.py && \
		../$(BIN)/python flux_accuracy.py && ../$(BIN)/python stability.py && \
		../$(BIN)/python savings.py

clean:
	rm -rf results .snakemake
