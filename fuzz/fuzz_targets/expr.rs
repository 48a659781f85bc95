//! The expression parser and evaluators: any text parses or gives an error at an offset inside
//! the text; a parsed expression prints in a form that parses back to itself, the compiled
//! program agrees with the tree, its derivative is an expression too, and the interval
//! enclosures on a box and on a point of it intersect (both hold the exact value there).
#![no_main]

use libfuzzer_sys::fuzz_target;
use scalecert::expr::{parse, Var};
use scalecert::interval::Interval;

fuzz_target!(|data: &[u8]| {
    if data.len() < 3 {
        return;
    }
    let (nums, text) = data.split_at(3);
    let Ok(src) = std::str::from_utf8(text) else {
        return;
    };
    let e = match parse(src, &[Var::X, Var::T]) {
        Ok(e) => e,
        Err(err) => {
            assert!(err.offset <= src.len(), "error offset past the text");
            return;
        }
    };
    let printed = e.to_string();
    let back = parse(&printed, &[Var::X, Var::T]).expect("the printed form parses");
    assert_eq!(back, e, "`{src}` printed as `{printed}`");
    // Points from the input bytes, in [-8, 8).
    let x = f64::from(nums[0] as i8) / 16.0;
    let t = f64::from(nums[1]) / 16.0;
    let w = f64::from(nums[2]) / 64.0;
    let tree = e.eval(x, t);
    let compiled = e.compile().eval(x, t);
    assert!(
        tree.to_bits() == compiled.to_bits() || (tree.is_nan() && compiled.is_nan()),
        "`{src}` at ({x}, {t}): tree {tree} vs compiled {compiled}"
    );
    let d = e.derivative(Var::X);
    let _ = d.eval(x, t);
    let wide = e.eval_interval(Interval::new(x - w, x + w), Interval::new(t, t + w));
    let point = e.eval_interval(Interval::point(x), Interval::point(t));
    // Both contain the exact value at the point, so they meet. (Containment of the point
    // enclosure is not a law here: an enclosure on the box may be sharper at an endpoint,
    // e.g. a^(-x^42) is exactly 1 where x^42 is exactly 0.)
    if let (Ok(wide), Ok(point)) = (wide, point) {
        assert!(
            wide.lo() <= point.hi() && point.lo() <= wide.hi(),
            "`{src}`: enclosure {wide:?} on the box misses {point:?} at ({x}, {t})"
        );
    }
});
