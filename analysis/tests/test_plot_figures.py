"""The static figures fixed in issue 16: the heat-map on the field with a colour bar and
a scale, the box plot's marks explained, planning time on a log axis."""

from __future__ import annotations

import numpy as np
import pytest
from navbench.analysis import logs, pipeline, plots
from viewer_runs import crash_run


@pytest.fixture(scope="module")
def analysed(tmp_path_factory):
    folder = tmp_path_factory.mktemp("plots") / "run"
    log = crash_run(folder, tasks=3)
    found, analysis = pipeline.analyse([folder], progress=False)
    return analysis, logs.read_frames(log)


def test_heatmap_is_on_the_field_with_colour_bar_and_scale(analysed):
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    analysis, frames = analysed
    fig, ax = plots.plt.subplots()
    task = analysis.tasks.iloc[0]
    total = plots.dispersion_heatmap(ax, task, frames.telemetry, frames.samples)
    assert total and total > 0
    assert len(fig.axes) == 2 and "cell value" in fig.axes[1].get_ylabel()  # the colour bar
    assert any(isinstance(a, AnchoredSizeBar) for a in ax.artists)
    assert len(ax.patches) >= 5  # the field: carpet, outline, circle, defense areas, goals
    image = ax.get_images()[0]
    assert image.get_cmap().name != "gray_r" and np.ma.is_masked(image.get_array())
    plots.plt.close(fig)


def test_box_plot_explains_its_mean_and_histogram_is_log(analysed):
    analysis, _ = analysed
    fig, ax = plots.plt.subplots()
    plots.distribution(ax, analysis.tasks, "total_time_s")
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "mean" in labels and "median" in labels
    plots.plt.close(fig)
    fig, ax = plots.plt.subplots()
    plots.planning_histogram(ax, analysis.planning_us)
    assert ax.get_xscale() == "log"
    plots.plt.close(fig)
