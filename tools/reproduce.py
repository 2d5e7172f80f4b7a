#!/usr/bin/env python3
"""From a checkout: the `ims-reproduce` command (ims_cosim.reproduce), whose package sits beside this file."""

import sys

from ims_cosim.reproduce import main

if __name__ == "__main__":
    sys.exit(main())
