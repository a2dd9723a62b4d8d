"""pyplot for figure files, on the Agg backend chosen here once.

Campaigns, training and CI run without a display and only write PNGs: importing pyplot from
here, not from matplotlib, keeps any module from picking a GUI backend first.
"""

import matplotlib

matplotlib.use('Agg')

from matplotlib import pyplot  # noqa: E402

__all__ = ['pyplot']
