"""Responses of a model: frequency-domain random response (track), steady sine,
transmissibility, and time simulation (single designs, these modules); the
excitation cases (:mod:`.cases`); and the batched sweeps over many designs
(:mod:`railride.analysis.batched`).

Layer 5 (uses track, vehicle, plotting, comfort).
"""

from .._lazy import attach

_EXPORTS = {
    "bands": ['BAND_HALF_WIDTH', 'Band', 'BandShares', 'BandChange', 'band_shares', 'compare_bands', 'mode_band_label', 'natural_modes'],
    "batched": ['COEFFICIENTS', 'OUTPUT_PARTS', 'AffineHalfVehicle', 'stage_coefficients', 'coefficient_weights', 'check_weights',
                'TRACK_METHODS', 'ResponseEvaluator', 'SineEvaluator', 'GridEvaluator', 'ResidueEvaluator',
                'NetworkResidueEvaluator', 'residue_variance'],
    "cases": ['CASES', 'SineCase', 'TrackCase', 'check_case'],
    "frequency_response": ['h2_norm', 'transmissibility', 'Transmissibility', 'sine_response', 'SineResponse'],
    "peaks": ['Peak', 'resonance_peaks'],
    "random_response": ['RIDE_METHODS', 'TrackResponse', 'coherent_input', 'coherent_sum', 'integration_grid', 'shared_track_grid', 'integrate_psd', 'wheel_response', 'coherent_response', 'track_response_rms', 'ride_metric', 'RideMetric', 'output_psd', 'OutputPSD', 'speed_sweep', 'SpeedSweep'],
    "time_simulation": ['SimulationResult', 'simulate', 'simulate_system', 'sine_input', 'ACCELERATION_OUTPUTS', 'time_vector', 'check_sampling', 'MAX_SAMPLES', 'MIN_SAMPLES_PER_PERIOD', 'track_input', 'TRACK_RAMP_S'],
}

__getattr__, __dir__, __all__ = attach(__name__, _EXPORTS)
