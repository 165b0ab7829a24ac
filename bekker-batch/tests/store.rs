//! `store_lanes` against its formula, `(values[i] − offset) · scale` or `offset · scale`
//! (a copy of `values[i]` where the offset is +0 and the scale 1), bit for bit: streamed or
//! not, at every alignment of the output (its first element at each of the four 8-byte
//! positions of a 32-byte line) and every length through several 4-element blocks, on values
//! that carry signs, NaN (a signalling one too), infinities and subnormals.

use bekker_batch::store_lanes;

/// Values of every kind a row carries, cycled.
const KINDS: [f64; 10] = [
    // A signalling NaN, which arithmetic would quiet: a copy keeps it.
    f64::from_bits(0x7FF0_0000_0000_0001),
    1.5,
    -0.0,
    0.0,
    f64::NAN,
    f64::INFINITY,
    -f64::INFINITY,
    5e-324,
    -123.456e7,
    0.1,
];

fn values(len: usize) -> Vec<f64> {
    (0..len)
        .map(|i| KINDS[i % KINDS.len()] * (1.0 + i as f64 / 7.0))
        .collect()
}

#[test]
fn every_alignment_and_length_is_the_formula_to_the_bit() {
    let source = values(80);
    for (offset, scale) in [
        (0.0, 1.0),
        (-0.0, 1.0),
        (0.0, 6894.757),
        (2.5, 0.0254),
        (-1.0, -3.0),
    ] {
        for start in 0..4 {
            for len in 0..70 {
                for given in [true, false] {
                    for stream in [true, false] {
                        let mut buffer = vec![7.0; start + len + 3];
                        let out = &mut buffer[start..start + len];
                        let values = given.then_some(&source[..len]);
                        store_lanes(values, (offset, scale), out, stream);
                        for (i, &got) in out.iter().enumerate() {
                            let copy = offset.to_bits() == 0 && scale == 1.0;
                            let want = match values {
                                Some(v) if copy => v[i],
                                Some(v) => (v[i] - offset) * scale,
                                None => offset * scale,
                            };
                            assert_eq!(got.to_bits(), want.to_bits(), "{start} {len} {i} {stream}");
                        }
                        // Nothing beside the output is written.
                        assert!(buffer[..start].iter().all(|&v| v == 7.0));
                        assert!(buffer[start + len..].iter().all(|&v| v == 7.0));
                    }
                }
            }
        }
    }
}

#[test]
fn values_shorter_than_the_output_give_nan_not_a_read_past_them() {
    for stream in [true, false] {
        let mut out = [1.0; 9];
        store_lanes(Some(&[1.0; 8]), (0.0, 1.0), &mut out, stream);
        assert!(out.iter().all(|v| v.is_nan()));
    }
}
