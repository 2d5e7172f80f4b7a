#!/usr/bin/env python3
"""From a checkout: the `ims-robustness` command (ims_batch.robustness), whose package sits beside this file."""

import sys

from ims_batch.robustness import main

if __name__ == "__main__":
    sys.exit(main())
