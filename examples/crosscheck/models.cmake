# Per-FMU cross-check settings (included by CMakeLists.txt). Common choices:
# * 0 to 5 s (the paper's window), fixed communication step 1 ms (the DefaultExperiment's 0.1 ms
#   would need 10x the rows for nothing: every input here changes on a 10 ms grid);
# * outputs every 10 ms: 501 rows, far below the rules' 1 MB per CSV;
# * inputs sampled every 10 ms (HOLD) and held; steps and sine switching times on that grid;
# * RelTol: for the plant, the comparison tolerance (its default solver, exact_hold, solves the
#   held-input plant exactly and uses no tolerance);
#   the controllers have no integrator, so there it is only the comparison tolerance.
# flm_test_lag is not included: it is the framework's test fixture (its interface changes with
# the framework's tests), not a model of this project, and a submitted FMU may never change.
set(controller_reltol_text
    "the FMU has no numerical integrator (its states, if any, are propagated exactly over each step by the matrix exponential, inputs held); RelTol only guides the comparison.")

flm_crosscheck_model(flm_plant
  DESCRIPTION "Servo-driven rotary flexible link (paper Eq. 1-3, Table 1), link length L = 0.5 m: x = [theta, alpha, theta_dot, alpha_dot], x' = A x + B V_m + E tau_d, tip = theta + alpha; solved exactly over each communication step with the inputs held (matrix exponential: the FMU's default solver, exact_hold; its parameter solver = cvode integrates with SUNDIALS CVODE instead)."
  INPUTS_TEXT "V_m (motor voltage, V): 0, +1 V from 0.5 s, -1 V from 1.5 s, 0 from 2.5 s, then 0.5 V sin(2 pi 1 Hz (t - 3)) from 3 s to 5 s. tau_d (torque on the link, N.m): a 5 mN.m pulse from 1.0 s to 1.2 s, which excites the link mode."
  RELTOL_TEXT "the comparison tolerance: the reference is the exact held-input solution (solver = exact_hold, the default), which uses no tolerance; with solver = cvode, a RelTol passed to fmi2SetupExperiment becomes CVODE's relative tolerance."
  STOP_TIME 5 STEP_SIZE 0.001 OUTPUT_INTERVAL 0.01 HOLD 0.01 REL_TOL 1e-11
  OUTPUTS theta alpha theta_dot alpha_dot tip
  SIGNALS "V_m=step(0.5, 1)+step(1.5, -2)+step(2.5, 1)+sine(0.5, 1, 3, 5)"
          "tau_d=step(1, 0.005)+step(1.2, -0.005)")

flm_crosscheck_model(flm_lqr
  DESCRIPTION "LQR state feedback V_m = N r - K x (paper Eq. 4-7), with K designed inside the FMU from its parameters (Riccati equation on the plant at L_design = 0.5 m, Q = diag(300, 300, 0, 0), R = 1), N = K_1. Static: no states."
  INPUTS_TEXT "r: 0, 1 rad from 0.1 s, -0.5 rad from 2.5 s. Measurements, driven open loop: theta = 0.8 sin(2 pi 0.4 t) rad; alpha = 0.05 sin(2 pi 4 (t - 0.5)) rad on [0.5, 4.5) s; theta_dot: 2 rad/s on [1, 3) s; alpha_dot = 0.5 sin(2 pi 4 (t - 0.5)) rad/s on [0.5, 4.5) s."
  RELTOL_TEXT "${controller_reltol_text}"
  STOP_TIME 5 STEP_SIZE 0.001 OUTPUT_INTERVAL 0.01 HOLD 0.01 REL_TOL 1e-9
  OUTPUTS V_m
  SIGNALS "r=step(0.1, 1)+step(2.5, -1.5)" "theta=sine(0.8, 0.4, 0, 5)" "alpha=sine(0.05, 4, 0.5, 4.5)"
          "theta_dot=step(1, 2)+step(3, -2)" "alpha_dot=sine(0.5, 4, 0.5, 4.5)")

flm_crosscheck_model(flm_pd
  DESCRIPTION "PD controller V_m = K_p (r - theta) - K_d theta_dot (paper Eq. 8, Table 2: K_p = 100, K_d = 2), derivative on the measured hub velocity. Static: no states."
  INPUTS_TEXT "r: 0, 1 rad from 0.1 s, -0.5 rad from 2.5 s. Measurements, driven open loop: theta = 0.8 sin(2 pi 0.4 t) rad; theta_dot: 2 rad/s on [1, 3) s."
  RELTOL_TEXT "${controller_reltol_text}"
  STOP_TIME 5 STEP_SIZE 0.001 OUTPUT_INTERVAL 0.01 HOLD 0.01 REL_TOL 1e-9
  OUTPUTS V_m
  SIGNALS "r=step(0.1, 1)+step(2.5, -1.5)" "theta=sine(0.8, 0.4, 0, 5)" "theta_dot=step(1, 2)+step(3, -2)")

flm_crosscheck_model(flm_hinf_paper
  DESCRIPTION "The paper's printed H-infinity controller (Eq. 16 unpacked as Eq. 11) as data: x_k' = A_k x_k + B_k alpha, V_m = C_k x_k + D_k alpha; the state is propagated exactly over each step with alpha held. r is unused (uniform controller interface)."
  INPUTS_TEXT "r: 0, 1 rad from 0.1 s (unused by the model). alpha: 0.05 rad from 0.2 s, plus 0.03 sin(2 pi 4 (t - 1)) rad on [1, 3) s, back to 0 from 3 s."
  RELTOL_TEXT "${controller_reltol_text}"
  STOP_TIME 5 STEP_SIZE 0.001 OUTPUT_INTERVAL 0.01 HOLD 0.01 REL_TOL 1e-9
  OUTPUTS V_m
  SIGNALS "r=step(0.1, 1)" "alpha=step(0.2, 0.05)+sine(0.03, 4, 1, 3)+step(3, -0.05)")

flm_crosscheck_model(flm_pd_hinf
  DESCRIPTION "PD/H-infinity integrated controller (paper Fig. 4): V_m = K_p (r - theta) - K_d theta_dot + u_hinf, u_hinf from the paper's Eq. 16 controller on alpha (state propagated exactly over each step)."
  INPUTS_TEXT "r: 0, 1 rad from 0.1 s, -0.5 rad from 2.5 s. Measurements, driven open loop: theta = 0.8 sin(2 pi 0.4 t) rad; theta_dot: 2 rad/s on [1, 3) s; alpha: 0.05 rad from 0.2 s, plus 0.03 sin(2 pi 4 (t - 1)) rad on [1, 3) s, back to 0 from 3 s."
  RELTOL_TEXT "${controller_reltol_text}"
  STOP_TIME 5 STEP_SIZE 0.001 OUTPUT_INTERVAL 0.01 HOLD 0.01 REL_TOL 1e-9
  OUTPUTS V_m u_hinf
  SIGNALS "r=step(0.1, 1)+step(2.5, -1.5)" "theta=sine(0.8, 0.4, 0, 5)" "theta_dot=step(1, 2)+step(3, -2)"
          "alpha=step(0.2, 0.05)+sine(0.03, 4, 1, 3)+step(3, -0.05)")

flm_crosscheck_model(flm_hinf_designed
  DESCRIPTION "The project's robust controller: H-infinity central controller (Glover-Doyle) synthesised inside the FMU from its weights on the plant at L_design = 0.65 m; measurements r, theta, alpha, theta_dot, alpha_dot; V_m = C_k x_k, state propagated exactly over each step with the measurements held."
  INPUTS_TEXT "r: 0, 1 rad from 0.1 s, -0.5 rad from 2.5 s. Measurements, driven open loop: theta = 0.8 sin(2 pi 0.4 t) rad; alpha = 0.05 sin(2 pi 4 (t - 0.5)) rad on [0.5, 4.5) s; theta_dot: 2 rad/s on [1, 3) s; alpha_dot = 0.5 sin(2 pi 4 (t - 0.5)) rad/s on [0.5, 4.5) s."
  RELTOL_TEXT "${controller_reltol_text}"
  STOP_TIME 5 STEP_SIZE 0.001 OUTPUT_INTERVAL 0.01 HOLD 0.01 REL_TOL 1e-9
  OUTPUTS V_m
  SIGNALS "r=step(0.1, 1)+step(2.5, -1.5)" "theta=sine(0.8, 0.4, 0, 5)" "alpha=sine(0.05, 4, 0.5, 4.5)"
          "theta_dot=step(1, 2)+step(3, -2)" "alpha_dot=sine(0.5, 4, 0.5, 4.5)")

flm_crosscheck_model(flm_step
  DESCRIPTION "Reference signal: r = r_final for t >= t_step, else r_initial (right-continuous). With the start values (r_initial = 0, r_final = 1, t_step = 0) r is 1 rad from t = 0 on."
  RELTOL_TEXT "${controller_reltol_text}"
  STOP_TIME 5 STEP_SIZE 0.001 OUTPUT_INTERVAL 0.01 HOLD 0.01 REL_TOL 1e-9
  OUTPUTS r)
