//! Tests of `system.rs` (kept apart so that the module stays below 600 lines).

use super::*;
use crate::{Model, Scenario, TrackKind};

#[test]
fn reused_contacts_equal_fresh_evaluations_bit_for_bit() {
    // While every evaluation scans, a wheelset whose inputs did not change keeps its last
    // contact result: a sequence of one-coordinate perturbations, as in the static solve's
    // Jacobian, gives the same forces, contacts and rail loads as a fresh system each time.
    let model = Model::default_model().with_track(TrackKind::Ballasted);
    let sc = Scenario::default();
    let mut sys = build_system(&model, &sc).unwrap();
    sys.contact_scan_interval = 1;
    sys.creep_on = false;
    let mut q = [0.0; N_DOF];
    for w in 0..4 {
        q[crate::vehicle::ix(3 + w, crate::vehicle::dof::Z)] = 2e-5;
    }
    let y = sys.vehicle.relaxed_aux(&q);
    let mut perturbed = Vec::new();
    for k in [0, 17, 17, 3, 22, 22, 8] {
        let mut qk = q;
        qk[k] += 1e-7;
        perturbed.push(qk);
        perturbed.push(q);
    }
    for qk in &perturbed {
        let mut a = [0.0; N_DOF];
        sys.vehicle_residual(qk, &y, &mut a);
        let mut fresh = build_system(&model, &sc).unwrap();
        fresh.contact_scan_interval = 1;
        fresh.creep_on = false;
        let mut b = [0.0; N_DOF];
        fresh.vehicle_residual(qk, &y, &mut b);
        assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
        // (Debug text: a contact without a competing basin holds a NaN, never equal to itself.)
        assert_eq!(
            format!("{:?}{:?}", sys.contacts, sys.rail_loads),
            format!("{:?}{:?}", fresh.contacts, fresh.rail_loads)
        );
    }
    assert!(sys.memo.iter().all(Option::is_some));
}
