#!/usr/bin/env python3
"""From a checkout: the `ims-campaign` command (ims_batch.cli), whose package sits beside this file."""

import sys

from ims_batch.cli import main

if __name__ == "__main__":
    sys.exit(main())
