"""Active suspension: actuated plants, LQR / lqr-track / LQG / H2-LMI / skyhook
designs and their evaluation under the coherent track.

Layer 6 (uses analysis and below).
"""

from .._lazy import attach

_EXPORTS = {
    "evaluation": ['track_cost', 'RIDE_OUTPUTS', 'FLOOR_OUTPUTS', 'ActiveEvaluation', 'ActuatorForces', 'evaluate_controller', 'GOAL_REDUCTION_PERCENT', 'comfort_goal', 'ActiveComparison', 'compare_with_passive', 'COMPARED_METRICS'],
    "h2": ['h2_lmi_gain', 'h2_lmi_design'],
    "lqg": ['ACCELEROMETER_NOISE', 'DEFLECTION_SENSOR_NOISE', 'lqg_design', 'sensor_noise_rms', 'DEFAULT_MEASUREMENTS'],
    "lqr": ['lqr_gain', 'lqr_design', 'resolve_cost', 'lqr_track_design', 'TRACK_VELOCITY_BANDWIDTH_HZ', 'INFORMATION', 'lqr_cost'],
    "names": ['ACTUATOR_LAYOUTS', 'CONTROLLERS'],
    "plants": ['ActuatedPlant', 'actuated_plant', 'force_input_name', 'remove_unreachable_marginal_modes'],
    "problem": ['FORCE_SCALE_N', 'DEFLECTION_SCALE_M', 'DesignProblem', 'ControllerDesign', 'default_performance', 'design_problem', 'passive_design', 'evaluation_outputs', 'COSTS', 'DEFAULT_COST', 'cost_performance', 'FEEDBACK_STATES', 'physical_state_shift'],
    "skyhook": ['skyhook_design'],
    "tuning": ['RHO_RANGE', 'C_SKY_RANGE', 'design_controller'],
}

__getattr__, __dir__, __all__ = attach(__name__, _EXPORTS)
