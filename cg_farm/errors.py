# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The farm's one error type: a fault in what it was given, never worth a retry."""


class FarmInputError(Exception):
    """Input the farm cannot use (a missing .blend, an empty frame range, NaN rays, a
    scheduler that does not answer ...). The message names the file, frame or ray range
    and says what is wrong; the command line prints it and exits with status 2."""
