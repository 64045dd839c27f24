"""Every figure railride draws; result objects' ``.plot()`` delegate here.

Layer 2, rendering only (uses comfort and the core; draws results by the attributes they
provide; the ``.plot()`` methods of the layers above import it).
"""

from .._lazy import attach

_EXPORTS = {
    "design_plots": ['plot_sweep_map', 'plot_sweep_line', 'plot_optimization_map', 'plot_pareto_front'],
    "reproduction_plots": ['plot_time_history', 'plot_ride_index_over_time', 'write_reproduction_figures', 'PAPER_FIGURE_OF'],
    "response_plots": ['plot_bode', 'plot_psd', 'plot_speed_sweep', 'plot_simulation', 'plot_track_profile', 'save_figure', 'plot_frequency_response', 'plot_ride_metrics'],
    "signal_labels": ['signal_label', 'weighting_label'],
    "study_plots": ['design_styles', 'design_legend', 'panel_grid', 'plot_design_psd', 'plot_design_transmissibility', 'plot_design_speed', 'plot_weight_map', 'plot_floor_profile', 'PSD_DECADES', 'MAX_PANELS'],
}

__getattr__, __dir__, __all__ = attach(__name__, _EXPORTS)
