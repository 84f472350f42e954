"""The system tests (test/*_test.sh) and the reproduction script (scripts/reproduce) as code. Each
module is run as `python3 -m tractor_coop_systest.<module> ...` by its thin shell wrapper, with
scripts/lib on PYTHONPATH (scripts/lib/systest_env.sh); check_util and fault_harness beside this
package are the shared helpers.

REPO is the repository's root, the one place the system tests derive it.
"""
import os

REPO = os.path.realpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
