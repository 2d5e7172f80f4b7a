//! Runs `ims_control::update` N times on a Cortex-M4F (qemu's MPS2 AN386) and reports the instructions
//! per update, counted by the CMSDK timer 0 on qemu's virtual clock with `-icount shift=0` (1 instruction
//! = 1 ns; the timer runs at 25 MHz, so one tick = 40 instructions). This is an instruction count, not a
//! cycle count: qemu does not model the M4's pipeline, flash wait states or the cycles of soft-float calls.
#![no_std]
#![no_main]

use core::hint::black_box;
use core::ptr::{read_volatile, write_volatile};

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use ims_control::{ControllerParams, ControllerState, Measurements};

/// CMSDK APB timer 0 of the MPS2 boards: CTRL, VALUE, RELOAD.
const TIMER0: usize = 0x4000_0000;
const TIMER_HZ: u64 = 25_000_000;
const UPDATES: u32 = 1000;

fn timer_start() {
    // SAFETY: the CMSDK timer's documented registers on this board; nothing else uses them.
    unsafe {
        write_volatile((TIMER0 + 0x8) as *mut u32, u32::MAX);
        write_volatile((TIMER0 + 0x4) as *mut u32, u32::MAX);
        write_volatile(TIMER0 as *mut u32, 1);
    }
}

fn timer_ticks() -> u32 {
    // SAFETY: as in timer_start; VALUE counts down from RELOAD.
    u32::MAX - unsafe { read_volatile((TIMER0 + 0x4) as *const u32) }
}

/// A Case-1-like measurement sequence: the piston follows a slow rise under a growing load.
fn measurement(k: u32) -> Measurements {
    let t = k as f64 * 0.005;
    let x = 0.1 + 0.05 * t;
    Measurements {
        x,
        x_dot: 0.05,
        p1: 4e6 + 1e5 * t,
        p2: 2e6,
        x_d: x + 1e-3,
    }
}

/// Instructions the timer reports for a loop of exactly 10 instructions x 100 000 (8 nop, subs, bne):
/// the calibration of the count (1 000 000 when the clock model holds).
fn calibration() -> u64 {
    let t0 = timer_ticks();
    // SAFETY: a register-only countdown loop; no memory is touched.
    unsafe {
        core::arch::asm!(
            "2:", "nop", "nop", "nop", "nop", "nop", "nop", "nop", "nop", "subs {n}, {n}, #1", "bne 2b",
            n = inout(reg) 100_000u32 => _,
        );
    }
    timer_ticks().wrapping_sub(t0) as u64 * (1_000_000_000 / TIMER_HZ)
}

#[entry]
fn main() -> ! {
    timer_start();
    hprintln!("calibration: 1000000 instructions counted as {}", calibration());
    let params = ControllerParams::default();
    let mut state = ControllerState::new(&params, &measurement(0));
    let mut u = 0.0;
    let t0 = timer_ticks();
    for k in 1..=UPDATES {
        if cfg!(feature = "baseline") {
            u += black_box(measurement(k)).x;
        } else {
            let (next, out) = ims_control::update(black_box(&params), black_box(&state), &black_box(measurement(k)));
            state = next;
            u += out.u_v1;
        }
    }
    let ticks = timer_ticks().wrapping_sub(t0) as u64;
    let per_update_insns = ticks * (1_000_000_000 / TIMER_HZ) / UPDATES as u64;
    hprintln!(
        "updates={} ticks={} instructions_per_update={} u_sum={} state_bytes={} params_bytes={}",
        UPDATES,
        ticks,
        per_update_insns,
        u,
        core::mem::size_of::<ControllerState>(),
        core::mem::size_of::<ControllerParams>()
    );
    debug::exit(if u.is_finite() {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {}
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    debug::exit(debug::EXIT_FAILURE);
    loop {}
}
