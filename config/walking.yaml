# Walking pattern generator (include/humanoid_mldof/walking/walking_config.h).
# SI units; angles in degrees (keys ending in _deg), converted to radians at load.
# Every time must be a whole number of dt. Missing keys keep these defaults; unknown keys fail.

# --- timing ---------------------------------------------------------------------------------
dt: 0.005                      # control period T [s] (200 Hz)
preview_time: 1.6              # preview horizon [s] -> N = 320 samples (0.8 s is too short)
step_period: 0.8               # one step = double support + single support [s]
double_support_ratio: 0.2      # share of the step in double support (0.16 s)
initial_standing_time: 1.6     # still before the first ZMP transfer [s]; >= preview_time, so the
                               # controller starts at rest without a transient (2 cm with 1.0 s)
final_standing_time: 1.0       # still after the last step, the CoM settles [s]
stop_standing_time: 0.8        # still before and after a waist change or a joint motion [s]
start_stop_transfer_time: 0.8  # first/last ZMP transfer of a walking segment [s]

# --- ZMP reference ----------------------------------------------------------------------------
zmp_inward_offset: 0.05        # single-support ZMP reference this far from the support sole's
                               # centre towards the other foot [m] (< half the sole width,
                               # 0.069 m): base_link sways 0.037-0.044 m sideways instead of
                               # 0.080-0.091 m with it at the centre; the multibody ZMP keeps
                               # >= 1.42 cm inside the support polygon (`sway` prints both)

# --- step limits: swing-foot landing relative to the support sole (per step) -----------------
max_forward: 0.15              # [m]
max_backward: 0.05             # [m]
max_lateral: 0.08              # outward beyond the nominal stance (2 x 0.095 m) [m]
max_turn_deg: 15               # outward (toe-out) yaw per step [deg]
max_turn_inward_deg: 15        # toe-in yaw per step [deg]: the inner foot of a turn lands
                               # turned inwards, so a turn alternates the feet at max_turn per
                               # step (90 deg in place: 7 steps, 5.6 s of stepping; with 0 the
                               # inner foot closes up: 12 steps, 9.6 s). Measured, `sway --toe-in` (turns
                               # in place and mixed walks, waist 0.39-0.67 m, 0 to 15 deg): the
                               # sequencer takes every toe-in up to 15 deg (its sole_clearance,
                               # reach and joint-limit checks pass; least gap between the soles
                               # 1.50 cm), the multibody ZMP keeps >= 1.64 cm inside the support
                               # polygon on the turns (1.64 cm with 0) and 1.46 cm over all
                               # (unchanged); beyond max_turn a toe-in is never needed
min_foot_separation: 0.16      # minimum lateral distance of the sole centres [m]
uneven_min_separation: 0.17    # a sidestep's feet alternate unevenly (footsteps.h): the outer
                               # foot lands up to nominal + max_lateral out, the inner one at
                               # least this far from the support [m] (0.95 m: 20 steps instead
                               # of 24 closing up). Measured (`walk --json`, sidesteps 0.3-0.95 m,
                               # diagonal and arc moves): multibody ZMP >= 1.39 cm inside the
                               # support polygon, `sway`'s walks >= 1.40 cm (1.42 cm before); with
                               # 0.16 it was 1.34 cm (18 steps for 0.95 m)
sole_clearance: 0.01           # minimum gap between the two sole rectangles [m]
reach_margin: 0.02             # hip-ankle distance <= thigh + shank - margin (double support) [m]
joint_limit_margin_deg: 2      # leg joints this far inside their limits at every step's sampled
                               # configurations (swing samples, estimated base), else more and
                               # shorter steps; a command no split can execute is rejected [deg]

# --- swing foot, waist ------------------------------------------------------------------------
swing_height: 0.05             # swing-foot apex [m]
waist_change_speed: 0.1        # peak speed of a waist-height change (quintic profile) [m/s],
                               # standing (a waist command) or while walking (a move with dz:
                               # one quintic over its steps, which must take long enough; a
                               # 0.2 m ramp over 5-8 steps, forward or sideways, lowering or
                               # raising: multibody ZMP >= 1.45 cm inside, as at a constant height)
min_waist_change_time: 0.5     # shortest waist-height change [s]

# --- upper-body joint motions (a Joints command: walking stops, the joints move, walking goes on)
joint_speed_ratio: 0.5         # peak speed of a joint motion (quintic profile) as a share of
                               # each joint's URDF velocity limit (0 < r <= 1)
min_joint_motion_time: 0.5     # shortest joint motion [s]

# --- ZMP preview control (Kajita 2003), cart-table model per axis ----------------------------
gravity: 9.80665               # [m/s^2]
Qe: 1.0                        # ZMP error weight
Qx: 0.0                        # state-increment weight
R: 1.0e-6                      # jerk-increment weight
gain_height_quantum: 0.005     # gains cached per CoM height rounded to this [m]
