"""Campaign figures: no kernel density drawn on too few runs to have a shape."""

from __future__ import annotations

import numpy as np
from monte_carlo import figures


def test_a_kernel_density_only_from_20_runs(tmp_path, monkeypatch):
    fitted: list[int] = []
    kde = figures.gaussian_kde
    monkeypatch.setattr(figures, 'gaussian_kde', lambda values: fitted.append(values.size) or
                        kde(values))
    figures.plot_histograms({'first entry [s]': np.arange(19.0)}, tmp_path / 'few.png')
    assert fitted == [] and (tmp_path / 'few.png').is_file()
    figures.plot_histograms({'first entry [s]': np.arange(20.0)}, tmp_path / 'enough.png')
    assert fitted == [20]
