//! Properties of the tracking line: the Kalman covariance stays symmetric
//! positive semi-definite whatever the gaps and measurements.

use armyant_tracking::ConstantVelocity;
use nalgebra::{Matrix4, Vector2, Vector4};
use proptest::prelude::*;

fn is_symmetric_psd(p: &Matrix4<f64>) -> Result<(), String> {
    let scale = p.abs().max().max(1.0);
    let asym = (p - p.transpose()).abs().max();
    if asym > 1e-12 * scale {
        return Err(format!("asymmetry {asym}"));
    }
    let min = p.symmetric_eigen().eigenvalues.min();
    if min < -1e-9 * scale {
        return Err(format!("eigenvalue {min}"));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn kalman_covariance_stays_symmetric_positive_semi_definite(
        q in 1e-9f64..10.0,
        r in 1e-6f64..100.0,
        steps in prop::collection::vec(
            (0.0f64..200.0, -1e3f64..1e3, -1e3f64..1e3, any::<bool>()),
            1..60,
        ),
    ) {
        let mut kf = ConstantVelocity::new(
            Vector4::zeros(),
            Matrix4::from_diagonal(&Vector4::new(1.0, 1.0, 10.0, 10.0)),
            q,
            r,
        );
        for (dt, zx, zy, seen) in steps {
            kf.predict(dt);
            prop_assert!(is_symmetric_psd(&kf.p).is_ok(), "{:?}", is_symmetric_psd(&kf.p));
            // A missed frame: predict only.
            if seen {
                kf.update(Vector2::new(zx, zy));
                prop_assert!(is_symmetric_psd(&kf.p).is_ok(), "{:?}", is_symmetric_psd(&kf.p));
            }
        }
    }
}
