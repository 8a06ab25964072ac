//! The step loop performs no heap allocation: a counting global allocator shows zero
//! allocations between the first and the last step of a flight.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use windborne::prelude::*;
use windborne::rng::flight_rng;
use windborne::scenario::start_state;

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn step_loop_does_not_allocate() {
    let gusts: [GustSpec; 3] = [
        GustSpec::None,
        GustSpec::Uniform(UniformGust::new(0.3, 0.6, StagePattern::default()).unwrap()),
        GustSpec::OrnsteinUhlenbeck(OuGust::vertical_lateral(0.2, 0.3, 0.5).unwrap()),
    ];
    for gust in gusts {
        let mut sim = Simulation::builder()
            .initial_state(start_state(0.5))
            .wind_speed(45.0)
            .gust(gust)
            .record_planes(&[20.0, 30.0])
            // targets too: the source building and a window downstream
            .buildings(&[windborne::targets::Building::kordi(0.5)])
            .facades(&[windborne::targets::Facade::new(glam::DVec3::new(15.0, 0.0, 3.0), 20.0, 20.0, 0.0).unwrap()])
            .time_step(0.01)
            .build()
            .unwrap();
        sim.step().unwrap();
        let before = ALLOCS.load(Ordering::SeqCst);
        let contact = sim.run_to_contact().unwrap();
        assert!(!sim.facade_passes().is_empty(), "the window records a pass");
        // and a second flight on the same simulation
        sim.restart(start_state(0.2), MeanWind::new(40.0), flight_rng(9, 1))
            .unwrap();
        sim.run_to_contact().unwrap();
        let after = ALLOCS.load(Ordering::SeqCst);
        assert_eq!(after - before, 0, "allocations in the step loop");
        assert!(contact.time > 1.0);
    }
}
