# Two commands on a fresh Debian machine:  `make demo` (the main job) and `make test`.
.PHONY: setup demo test lint clean

VENV := .venv
DEMO_OUT := out/perch_case2

setup:
	@bash scripts/setup.sh

# P4's Case II comparison: 100 Monte Carlo trials of all five controllers, paired seeds.
demo: setup
	$(VENV)/bin/mjctl compare perch.case2 --controllers asocc,socc,stsmc,tsmc,apid --trials 100 \
		--workers 2 -o $(DEMO_OUT) --json $(DEMO_OUT)/results.json
	$(VENV)/bin/mjctl render $(DEMO_OUT)/asocc/trial_00000.npz -o $(DEMO_OUT)/asocc_trial0.mp4 --size 960x540 --quiet
	@echo
	@echo "table:        $(DEMO_OUT)/table.md"
	@echo "figures:      $(DEMO_OUT)/fig_states.png fig_inputs.png fig_observer.png"
	@echo "trajectories: $(DEMO_OUT)/<controller>/trial_<seed>.npz   (mjctl.trajectory.load)"
	@echo "json:         $(DEMO_OUT)/results.json"
	@echo "video:        $(DEMO_OUT)/asocc_trial0.mp4   (mjctl render FILE [--compare FILE2 ...] -o OUT.mp4)"
	@echo "viewer:       $(VENV)/bin/mjctl view $(DEMO_OUT)   (then open http://127.0.0.1:8080)"

test:
	@bash scripts/setup.sh --with-browser
	$(VENV)/bin/pytest -q

lint: setup
	$(VENV)/bin/ruff check .

clean:
	rm -rf out .pytest_cache
