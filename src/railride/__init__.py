"""railride: railway ride comfort with a 9-DOF half-vehicle model.

The public API (everything is importable from ``railride``):

Parameters and model
    VehicleParameters, TABLE2, HalfVehicle, FrequencyResponse, DOFS, WHEEL_INPUTS,
    FLOOR_POINTS, FORMULATIONS, elements, modal_analysis, audit, PAPER_VALUES,
    CarBody, ModeShapeTable, read_mode_shapes, free_free_roots (flexible car body)

Time simulation and the paper's experiment
    simulate, simulate_system, sine_input, time_vector, SimulationResult,
    reproduce, Reproduction, sine_design

Weightings and ride metrics (ISO 2631-1, ISO 8041, EN 12299, Sperling)
    weighting, weighting_response, weighting_names, weight_signal, rms, running_rms,
    vibration_dose_value, maximum_transient_vibration_value, peak, crest_factor,
    basic_method_check, vibration_total_value, sperling_wz,
    sperling_wz_sinusoid, sperling_scale, iso2631_comfort, mean_comfort, en12299_comfort,
    load_measurement (see each module's ``__all__`` for the full list)

Track inputs and frequency-domain ride analysis
    track_spectrum, TrackSpectrum, wheel_delays, random_profile, track_response_rms,
    ride_metric, ride_index, output_psd, speed_sweep, transmissibility, sine_response,
    h2_norm, coherent_input, integration_grid, plot_bode, plot_psd, plot_speed_sweep

Damper optimization
    sweep, SweepResult, optimize_dampers, DamperProblem, pareto_front, grid_search

Active suspension
    actuated_plant, design_controller, evaluate_controller, lqr_gain, h2_lmi_gain

Report
    build_study_report, STUDY_SECTIONS (the report of ``railride report``)

Progress of long runs (what every ``progress=`` parameter takes)
    Progress

Errors (each subclasses a builtin)
    RailrideError, ParameterError, ArgumentTypeError, ModelError, ImproperOutputError, SignalError,
    WeightingError, TrackError, OptimizationError, ControllerError, ResultKeyError, ReportError
"""

from ._lazy import attach as _attach
from ._version import __version__

#: Public names and the module that defines each (imported on first use).
_EXPORTS = {
    "_progress": ['Progress'],
    "_errors": ['ArgumentTypeError', 'ControllerError', 'ImproperOutputError', 'ModelError', 'OptimizationError', 'ParameterError', 'RailrideError', 'ReportError', 'ResultKeyError', 'SignalError', 'TrackError', 'WeightingError'],
    "vehicle.parameters": ['PARAMETER_SETS', 'TABLE2', 'VehicleParameters'],
    "vehicle.suspension": ['DOFS', 'TRACK_INPUTS', 'WHEEL_INPUTS', 'elements'],
    "vehicle.model": ['FLOOR_POINTS', 'FORMULATIONS', 'FrequencyResponse', 'HalfVehicle'],
    "vehicle.modes": ['ModalAnalysis', 'Mode', 'modal_analysis'],
    "vehicle.car_body": ['CarBody', 'ModeShapeTable', 'read_mode_shapes', 'free_free_roots'],
    "paper.equation_audit": ['Audit', 'PAPER_VALUES', 'audit'],
    "paper.reproduction": ['Reproduction', 'SineDesign', 'reproduce', 'sine_design'],
    "analysis.time_simulation": ['ACCELERATION_OUTPUTS', 'SimulationResult', 'simulate', 'simulate_system', 'sine_input', 'time_vector'],
    "comfort.weighting_sets": ['SOURCES', 'SperlingParameters', 'WEIGHTING_PARAMETERS', 'WeightingParameters'],
    "comfort.filters": ['AnalogSection', 'analog_sections', 'third_octave_frequencies', 'weighting', 'weighting_names', 'weighting_parameters', 'weighting_response'],
    "comfort.digital": ['CANDIDATE_RATES_HZ', 'DIGITAL_TOLERANCE_DB', 'digital_error_db', 'digital_response', 'digital_sos', 'minimum_sampling_rate', 'weight_signal'],
    "comfort.metrics": ['AXIS_FACTORS', 'BasicMethodCheck', 'CREST_FACTOR_LIMIT', 'MTVV_RATIO_LIMIT', 'RUNNING_RMS_METHODS', 'VDV_RATIO_LIMIT', 'basic_method_check', 'crest_factor', 'maximum_transient_vibration_value', 'peak', 'rms', 'running_rms', 'vibration_dose_value', 'vibration_total_value'],
    "comfort.indices": ['EN12299_SCALE', 'ISO2631_COMFORT_BANDS', 'MeanComfort', 'SPERLING_EQ1_COEFFICIENT', 'SPERLING_SCALE', 'en12299_comfort', 'iso2631_comfort', 'mean_comfort', 'nmv_from_percentiles', 'ride_index', 'sperling_scale', 'sperling_wz', 'sperling_wz_combined', 'sperling_wz_sinusoid'],
    "comfort.measured": ['Measurement', 'TIMESTEP_TOLERANCE', 'TIME_COLUMN', 'load_measurement'],
    "comfort.record": ['RecordEvaluation', 'evaluate_record', 'MeanComfortEvaluation', 'evaluate_mean_comfort'],
    "track.spectra": ['FRA_DEFAULT_MAX_WAVELENGTH_M', 'MAX_SPEED_KMH', 'TRACK_SPECTRA', 'TrackProfile', 'TrackSpectrum', 'load_track', 'random_profile', 'speed_ms', 'track_spectrum', 'wheel_delays', 'wheel_offsets'],
    "analysis.random_response": ['OutputPSD', 'RIDE_METHODS', 'RideMetric', 'SpeedSweep', 'coherent_input', 'coherent_response', 'integrate_psd', 'integration_grid', 'output_psd', 'ride_metric', 'speed_sweep', 'track_response_rms', 'wheel_response'],
    "analysis.frequency_response": ['SineResponse', 'Transmissibility', 'h2_norm', 'sine_response', 'transmissibility'],
    "plotting.response_plots": ['plot_bode', 'plot_psd', 'plot_speed_sweep', 'save_figure'],
    "analysis.batched.affine": ['AffineHalfVehicle', 'stage_coefficients'],
    "analysis.batched.evaluator": ['ResponseEvaluator'],
    "design.sweeps": ['SweepResult', 'sweep'],
    "analysis.batched.partial_fractions": ['residue_variance'],
    "design.damper_problem": ['DamperProblem', 'Evaluation', 'MEASURES', 'Measure', 'OBJECTIVES', 'VARIABLES', 'parse_bounds', 'parse_constraints'],
    "design.optimization": ['OptimizationResult', 'grid_search', 'optimize_dampers'],
    "design.pareto": ['ParetoFront', 'pareto_front'],
    "active.names": ['ACTUATOR_LAYOUTS', 'CONTROLLERS'],
    "active.plants": ['ActuatedPlant', 'actuated_plant'],
    "active.evaluation": ['ActiveEvaluation', 'ActuatorForces', 'comfort_goal', 'evaluate_controller',
                          'ActiveComparison', 'compare_with_passive'],
    "active.tuning": ['design_controller'],
    "active.problem": ['ControllerDesign', 'passive_design'],
    "active.h2": ['h2_lmi_design', 'h2_lmi_gain'],
    "active.lqg": ['lqg_design'],
    "active.lqr": ['lqr_design', 'lqr_gain', 'lqr_track_design'],
    "active.skyhook": ['skyhook_design'],
    "comfort.naming": ['comfort_indices'],
    "study.spec": ['Study', 'Design', 'Case', 'load_study'],
    "study.evaluation": ['StudyResult', 'evaluate_study'],
    "report.study_report": ['STUDY_SECTIONS', 'build_study_report'],
}

__getattr__, __dir__, _names = _attach(__name__, _EXPORTS)
__all__ = ["__version__", *_names]
