//! `check` without a reference agrees with the reference (issue 28): on a generated building's
//! raw cloud, the reference model itself leaves no floor bare, and a model that has lost a
//! room shows that room's floor as floor in no room, as much as the reference says is bare.

use spacewise_eval::check::{check, Params, Scan};
use spacewise_synth::{generate, Difficulty, SynthOptions};

#[test]
fn a_lost_room_shows_as_floor_in_no_room_and_a_whole_model_shows_none() {
    for (seed, d) in [
        (100, Difficulty::Easy),
        (105, Difficulty::Medium),
        (110, Difficulty::Hard),
    ] {
        let b = generate(&SynthOptions::for_difficulty(seed, d));
        let c = &b.cloud;
        let pts: Vec<[f64; 3]> = (0..c.len()).map(|i| [c.x[i], c.y[i], c.z[i]]).collect();
        let p = Params::default();
        let whole = check(&b.reference, Some(Scan::Raw(&pts)), &p);
        let bare = whole.floor_outside.expect("floor points");
        assert!(bare < 0.03, "b{seed}: the reference leaves {bare:.3} bare");
        // The largest room lost.
        let mut lost = b.reference.clone();
        let k = (0..lost.spaces.len())
            .max_by(|&i, &j| lost.spaces[i].area.total_cmp(&lost.spaces[j].area))
            .unwrap();
        lost.spaces.remove(k);
        let truth = spacewise_eval::uncovered_share(&b.reference, &lost);
        let seen = check(&lost, Some(Scan::Raw(&pts)), &p)
            .floor_outside
            .unwrap();
        println!("b{seed}: whole {bare:.3}; one room lost: check {seen:.3}, reference {truth:.3}");
        assert!(truth > 0.05, "b{seed}: {truth}");
        assert!(
            (seen - truth).abs() < 0.04,
            "b{seed}: check says {seen:.3} of the floor is in no room, the reference {truth:.3}"
        );
    }
}
