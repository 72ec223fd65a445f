"""Foreign datasets of real pushes, read into checked arrays: the MIT push dataset (:mod:`~pushcli.data.mcube`).

Readers here check the conventions they rely on against the data (time order, force sign, the
object's outline), repair what is safely repairable, say so, and refuse the rest with the file
and the reason (docs/architecture.md#real-data-at-the-boundary). numpy and the standard library only;
h5py is imported when an HDF5 file is read (``pip install 'pushcli[data]'``).
"""

from __future__ import annotations

from pushcli.data import mcube
from pushcli.data.mcube import *  # noqa: F403  (the package's API is mcube's)

__all__ = mcube.__all__
