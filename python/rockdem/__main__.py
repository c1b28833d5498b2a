"""`python3 -m rockdem ARGS…` (and the `rockdem` script pip installs) run the `rockdem` program
the package carries, bin/rockdem, with the package's presets."""
import os
import sys

import rockdem  # sets ROCKDEM_PRESET_DIR to an installed package's own presets


def main():
    program = os.path.join(os.path.dirname(rockdem.__file__), "bin", "rockdem")
    if not os.access(program, os.X_OK):
        sys.exit(f"rockdem: {program}: the package's program is missing (reinstall the package: pip install .)")
    os.execv(program, [program] + sys.argv[1:])


if __name__ == "__main__":
    main()
