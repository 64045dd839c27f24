"""LQG: LQR with a Kalman filter on stated floor-accelerometer and
deflection-sensor signals.
"""

from __future__ import annotations
import control
import numpy as np
import scipy.linalg
from .._errors import ControllerError
from .._validate import instance_of, real_number
from .plants import ActuatedPlant
from .problem import ControllerDesign, _siso_track_filter, _with_track_states, _closed_loop_system, evaluation_outputs
from .lqr import _require_pbh, lqr_design, lqr_gain

__all__ = ['ACCELEROMETER_NOISE', 'DEFLECTION_SENSOR_NOISE', 'lqg_design', 'sensor_noise_rms', 'DEFAULT_MEASUREMENTS']


#: Accelerometer noise, one-sided amplitude spectral density (a good MEMS
#: or piezo-electric sensor: 1 mm/s^2/sqrt(Hz), about 100 micro-g/sqrt(Hz)).
#: [m/s^2/sqrt(Hz)]
ACCELEROMETER_NOISE = 1e-3

#: Suspension deflection sensor (LVDT) noise, one-sided amplitude spectral
#: density (10 micrometre/sqrt(Hz)). [m/sqrt(Hz)]
DEFLECTION_SENSOR_NOISE = 1e-5



# ------------------------------------------------------------------- LQG
def lqg_design(plant: ActuatedPlant, track_filter: control.StateSpace, rho: float = 1.0,
               performance=None, weighting="sperling-vertical", deflection_weight: float = 0.0,
               measurements=None, accelerometer_noise: float = ACCELEROMETER_NOISE,
               deflection_noise: float = DEFLECTION_SENSOR_NOISE,
               feedforward: bool = True) -> ControllerDesign:
    """LQG: an H2 regulator applied to a Kalman filter's estimates.

    The estimator model is the design problem's (plant and weighting-filter
    states) plus one copy of the track shaping filter per wheel, driven by
    independent unit white noises: the estimator ignores the coherence of the
    four wheel inputs (it cannot hold the exact delays); the evaluation uses
    the exact coherent input. The regulator is the LQR gain of the
    estimator model: on the plant and filter states it equals the gain of
    :func:`lqr_design`; with ``feedforward`` it adds a feedforward from the
    estimated track states, which is what makes the controller aware of the
    track's spectrum (a full-state LQR is optimal for white disturbances).

    Parameters
    ----------
    plant : ActuatedPlant
    track_filter : control.StateSpace
        SISO shaping filter from unit-intensity white noise to the vertical
        track displacement at the wheel, strictly proper. [m]
    rho, performance, weighting, deflection_weight
        As :func:`design_problem`.
    measurements : sequence of str, optional
        Measured plant outputs; default the floor accelerations above both
        bogies and the deflections of the secondary suspensions. Bogie
        accelerometers are not used: from wheel displacements their signals
        are improper (the primary dampers pass the track velocity), so they
        are not outputs of the displacement-form plant; a plant in the
        wheel-velocity form (an inerter between bogie and body) has them
        and may measure them (the estimator takes the track velocity from
        the shaping filter's states).
    accelerometer_noise : float
        One-sided noise density of each accelerometer (outputs ``*_ddot``). [m/s^2/sqrt(Hz)]
    deflection_noise : float
        One-sided noise density of each deflection sensor. [m/sqrt(Hz)]
    feedforward : bool
        Use the estimated track states in the regulator (default True).

    Returns
    -------
    ControllerDesign
        ``info`` holds the Kalman gain ``kalman_gain``, ``measurements``,
        the noise intensity ``measurement_noise_intensity`` [unit^2 s], the
        estimator model ``estimator`` (``x' = A x + B F + G n``,
        ``y = C x + D F``) and ``noise_input`` (closed-loop input matrix of
        the sensor noise).
    """
    instance_of("plant", plant, ActuatedPlant, "an ActuatedPlant (actuated_plant)")
    if measurements is None:
        measurements = list(DEFAULT_MEASUREMENTS)
    measurements = list(measurements)
    if not measurements:
        raise ControllerError("measurements: expected at least one measured output, got none")
    for name, v in (("accelerometer_noise", accelerometer_noise), ("deflection_noise", deflection_noise)):
        real_number(name, v, "(a noise density)", ControllerError, minimum=0, strict=True)
    tf = _siso_track_filter(track_filter)
    lq = lqr_design(plant, rho, performance, weighting, deflection_weight)
    prob = lq.problem
    nd = prob.A.shape[0]
    nw = len(plant.track_inputs)
    Ae, Be, Ge, Ct = _with_track_states(prob, tf)
    nt = Ae.shape[0] - nd
    Cm, Dmw, Dmu = plant.output_matrices(measurements)
    Emw = plant.velocity_matrix(measurements)     # zero unless the plant takes the wheel velocities
    Cmt = Dmw @ Ct
    if plant.E_w is not None:                     # w_dot = Ct At x_t (relative degree two, checked above)
        Cmt = Cmt + Emw @ Ct @ scipy.linalg.block_diag(*[tf.A] * nw)
    Cme = np.hstack([Cm, np.zeros((len(measurements), nd - plant.nstates)), Cmt])
    dens = np.array([accelerometer_noise if o.endswith("_ddot") else deflection_noise
                     for o in measurements])
    RN = np.diag(dens ** 2 / 2.0)     # two-sided intensity of a one-sided density
    QN = np.eye(nw)
    _require_pbh(Ae, Cme, "left", "measurements: the estimator is not detectable",
                 f"is not seen by {', '.join(measurements)}", "to be observable")
    try:
        L, _, _ = control.lqe(Ae, Ge, Cme, QN, RN)
    except Exception as exc:
        raise ControllerError(f"measurements: the Kalman filter Riccati equation failed ({exc})") from None
    L = np.asarray(L)
    if feedforward:
        # H2-optimal regulator of the estimator model: the LQR gain on the
        # plant and filter states (the Riccati equation decouples) plus a
        # feedforward from the estimated track states.
        Cze = np.hstack([prob.C_z, np.zeros((prob.C_z.shape[0], nt))])
        Ke, _ = lqr_gain(Ae, Be, Cze.T @ Cze, prob.D_zu.T @ prob.D_zu, Cze.T @ prob.D_zu)
    else:
        Ke = np.hstack([lq.gain, np.zeros((lq.gain.shape[0], nt))])
    # Closed loop: plant x_p (true, driven by the coherent track) + estimator xe.
    outs = evaluation_outputs(plant)
    Ce, Dew, Deu = plant.output_matrices(outs)
    A, Bu, Bw = plant.A, plant.B_u, plant.B_w
    Aee = Ae - L @ Cme - Be @ Ke      # the D_mu terms of y and of the innovation cancel
    Acl = np.block([[A, -Bu @ Ke], [L @ Cm, Aee]])
    Bcl = np.vstack([Bw, L @ Dmw])
    Ccl = np.hstack([Ce, -Deu @ Ke])
    Bn = np.vstack([np.zeros((plant.nstates, len(measurements))), L])
    # the wheel velocities (a plant with E_w) reach the loop through the measurements and the outputs
    Bd = np.vstack([np.zeros((plant.nstates, nw)), L @ Emw])
    cl = _closed_loop_system(plant, Acl, Bcl, Ccl, Dew, "closed_loop_lqg", outs, Bd, plant.velocity_matrix(outs))
    info = {"kalman_gain": L, "measurements": tuple(measurements), "measurement_noise_intensity": RN,
            "noise_input": Bn, "estimator": {"A": Ae, "B": Be, "G": Ge, "C": Cme, "D": Dmu}}
    return ControllerDesign("lqg", plant, cl, Ke, prob, float(rho), info)



def sensor_noise_rms(design: ControllerDesign) -> dict[str, float]:
    """RMS of every closed-loop output due to the LQG sensor noise alone.

    From the Lyapunov equation of the closed loop driven by the white
    measurement noise of ``info["measurement_noise_intensity"]``.

    Parameters
    ----------
    design : ControllerDesign
        An LQG design (:func:`lqg_design`).

    Returns
    -------
    dict
        Output name -> RMS. [output unit]

    Raises
    ------
    ControllerError
        For a design that is not LQG.
    """
    instance_of("design", design, ControllerDesign, "a ControllerDesign (design_controller)")
    if design.controller != "lqg":
        raise ControllerError(f"controller {design.controller!r}: sensor noise is defined for 'lqg' only")
    cl = design.closed_loop
    A, C = np.asarray(cl.A), np.asarray(cl.C)
    Bn, RN = design.info["noise_input"], design.info["measurement_noise_intensity"]
    X = scipy.linalg.solve_continuous_lyapunov(A, -Bn @ RN @ Bn.T)
    var = np.einsum("ij,jk,ik->i", C, X, C)
    return {o: float(np.sqrt(max(v, 0.0))) for o, v in zip(cl.output_labels, var)}


#: The LQG's sensors by default: floor accelerometers above both pivots, the secondary (vertical and
#: longitudinal) and primary vertical deflection sensors. Bogie accelerometers are left out: from
#: wheel displacements their signal contains the wheel velocity through the primary dampers
#: (improper), so a closed loop driven by the track displacements could not hold them; the primary
#: deflection sensors give the estimator the bogie motion instead.
DEFAULT_MEASUREMENTS = ("z_front_ddot", "z_rear_ddot", "deflection_z2_front", "deflection_z2_rear",
                        "deflection_x2_front", "deflection_x2_rear", "deflection_z1_w1", "deflection_z1_w2",
                        "deflection_z1_w3", "deflection_z1_w4")
