# Entry points for users and CI. Everything runs under Debian's /usr/bin/python3 with the catkin
# workspace in .ws/ (see README.md). 'make setup' is idempotent and quick when nothing is missing.
SHELL := /bin/bash
.DEFAULT_GOAL := help
.PHONY: help setup test test-noetic unit lint demo clean

help:
	@echo "make setup  install Debian packages (if missing) and build the catkin workspace .ws/"
	@echo "make demo   setup, then run the main job in the embedded simulator"
	@echo "make test   setup, then lint, rostest and pytest (unit + launch-level); last line: pytest's summary"
	@echo "make unit   the fast pytest unit tier only (no roscore)"
	@echo "make test-noetic  the unit tier under Python 3.8 with Ubuntu 20.04's numpy, OpenCV, SciPy, PyYAML"
	@echo "make clean  remove the workspace .ws/ and out/"
	@echo "Afterwards: source tools/env.sh (or .ws/devel/setup.bash) to use rosrun/roslaunch."

setup:
	@bash tools/setup.sh

test: setup
	@bash tools/run_tests.sh

test-noetic:
	@bash tools/test_noetic.sh

unit:
	@if [ -f .ws/devel/setup.bash ]; then source tools/env.sh; fi; PYENV_VERSION=system /usr/bin/python3 -m pytest -q test/unit

lint: setup
	@source tools/env.sh && flake8 src test scripts/* tools/*.py && catkin_lint -W2 --strict .ws/src/minitask5 && bash tools/lint_imports.sh

demo: setup
	@bash tools/demo.sh

clean:
	rm -rf .ws out
