//! Built-in self-test on `mps2-an386`: the SysTick interrupt "samples" the
//! pulse in flash at 10 kHz into the sample queue, the main loop runs the
//! firmware (evaluator, the `window` fire algorithm latched beside it, and
//! the fire line it drives), and the result is reported over semihosting.
//! QEMU exits with success only if both RTTFs match the closed form within
//! 0.1 ms, no sample was lost, the fire line pulsed once, and the
//! algorithm's fire step is the one the build script computed on the host.
//!
//! With the `defmt` feature the same report goes out as defmt frames over
//! semihosting (`defmt-semihosting`), and nothing else does: semihosting text
//! on the same console would corrupt the frames. The host decodes them with
//! `defmt-print -e ELF` (`scripts/firmware-toolchain.sh selftest-defmt`).
//!
//! On the host this file builds to an empty `main` (the logic is tested in
//! `rttf_firmware_mps2::selftest`).
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(not(target_os = "none"))]
fn main() {}

#[cfg(target_os = "none")]
mod app {
    use core::cell::RefCell;

    use cortex_m::peripheral::syst::SystClkSource;
    use cortex_m_rt::{entry, exception};
    use cortex_m_semihosting::debug;
    #[cfg(not(feature = "defmt"))]
    use cortex_m_semihosting::hprintln;
    use critical_section::Mutex;
    #[cfg(feature = "defmt")]
    use defmt_semihosting as _;
    use heapless::spsc::Queue;
    #[cfg(feature = "defmt")]
    use rttf_core::Phase;
    use rttf_core::{Evaluator, StepOutcome};
    use rttf_firmware::{Firmware, Sample, SampleProducer};
    use rttf_firmware_mps2::mps2::FireLed;
    use rttf_firmware_mps2::pulse::{ALGORITHM_SPEC, EXPECTED_FIRE_STEP, EXPECTED_RTTF_S, PULSE_G};
    use rttf_firmware_mps2::selftest::{self, SAMPLES, TableSensor};

    /// A report line: semihosting text, or with the `defmt` feature a defmt
    /// frame at level `info` (the same format string and arguments).
    #[cfg(not(feature = "defmt"))]
    macro_rules! say {
        ($($arg:tt)*) => { hprintln!($($arg)*) };
    }
    #[cfg(feature = "defmt")]
    macro_rules! say {
        ($($arg:tt)*) => { defmt::info!($($arg)*) };
    }
    /// A failure line: as `say!`, at level `error` with defmt.
    #[cfg(not(feature = "defmt"))]
    macro_rules! say_error {
        ($($arg:tt)*) => { hprintln!($($arg)*) };
    }
    #[cfg(feature = "defmt")]
    macro_rules! say_error {
        ($($arg:tt)*) => { defmt::error!($($arg)*) };
    }

    /// The phase as the report prints it: `Debug` for the text, the variant's
    /// name for defmt (`Phase` has no `defmt::Format`; no `core::fmt` here).
    #[cfg(not(feature = "defmt"))]
    macro_rules! phase {
        ($p:expr) => {
            $p
        };
    }
    #[cfg(feature = "defmt")]
    macro_rules! phase {
        ($p:expr) => {
            PhaseName($p)
        };
    }
    #[cfg(feature = "defmt")]
    struct PhaseName(Phase);
    #[cfg(feature = "defmt")]
    impl defmt::Format for PhaseName {
        fn format(&self, f: defmt::Formatter<'_>) {
            // Literal text: a `str` argument would be quoted under `{:?}`.
            match self.0 {
                Phase::AwaitingFirstSample => defmt::write!(f, "AwaitingFirstSample"),
                Phase::Armed => defmt::write!(f, "Armed"),
                Phase::Debouncing => defmt::write!(f, "Debouncing"),
                Phase::InEvent => defmt::write!(f, "InEvent"),
                Phase::Latched => defmt::write!(f, "Latched"),
            }
        }
    }

    /// mps2-an386 system clock, Hz.
    const SYSCLK_HZ: u32 = 25_000_000;
    const SAMPLE_HZ: u32 = 10_000;

    struct Isr {
        producer: SampleProducer<'static>,
        sensor: TableSensor,
        remaining: u32,
    }

    static ISR: Mutex<RefCell<Option<Isr>>> = Mutex::new(RefCell::new(None));

    /// The per-sample step of the core alone (kept out of line so that the
    /// instruction count can be read off the disassembly).
    #[inline(never)]
    fn core_step(ev: &mut Evaluator<1>, x: f32) -> StepOutcome {
        ev.step(x)
    }

    /// The firmware's per-sample work in the main loop: gap, step, fire line.
    #[inline(never)]
    fn firmware_step(fw: &mut Firmware<2, FireLed>, s: Sample) -> StepOutcome {
        fw.process(s)
    }

    #[exception]
    fn SysTick() {
        critical_section::with(|cs| {
            if let Some(isr) = ISR.borrow_ref_mut(cs).as_mut() {
                if isr.remaining > 0 {
                    isr.producer.sample(&mut isr.sensor);
                    isr.remaining -= 1;
                }
            }
        });
    }

    fn fail(msg: &str) -> ! {
        say_error!("selftest: FAIL: {}", msg);
        debug::exit(debug::EXIT_FAILURE);
        #[allow(clippy::empty_loop)]
        loop {}
    }

    #[entry]
    fn main() -> ! {
        let Some(queue) = cortex_m::singleton!(: Queue<Sample, 64> = Queue::new()) else {
            fail("queue")
        };
        let (producer, mut consumer) = queue.split();
        let Some(led) = FireLed::take() else {
            fail("fire line")
        };
        let Ok(mut fw) = selftest::firmware(led) else {
            fail("configuration")
        };
        critical_section::with(|cs| {
            ISR.borrow_ref_mut(cs).replace(Isr {
                producer: SampleProducer::new(producer),
                sensor: TableSensor::default(),
                remaining: SAMPLES,
            });
        });

        let Some(mut cp) = cortex_m::Peripherals::take() else {
            fail("core peripherals")
        };
        cp.SYST.set_clock_source(SystClkSource::Core);
        cp.SYST.set_reload(SYSCLK_HZ / SAMPLE_HZ - 1);
        cp.SYST.clear_current();
        cp.SYST.enable_interrupt();
        cp.SYST.enable_counter();

        let mut processed: u32 = 0;
        let mut fire_seen_high = false;
        loop {
            while let Some(s) = consumer.dequeue() {
                firmware_step(&mut fw, s);
                processed += 1 + s.lost_before;
                fire_seen_high |= fw.fire_line().pin().is_high();
            }
            let done = critical_section::with(|cs| {
                ISR.borrow_ref(cs).as_ref().is_none_or(|i| i.remaining == 0)
            });
            if done && !consumer.ready() {
                break;
            }
            cortex_m::asm::wfi();
        }
        cp.SYST.disable_counter();
        cp.SYST.disable_interrupt();
        let (overruns, read_errors) = critical_section::with(|cs| {
            ISR.borrow_ref(cs).as_ref().map_or((0, 0), |i| {
                (i.producer.overruns(), i.producer.read_errors())
            })
        });

        // The core alone, N = 1, on the same table (and the figure for the
        // instruction count).
        let Ok(mut ev1) = Evaluator::new(&rttf_core::Config::<1>::new(
            selftest::config().sample_period_s,
        )) else {
            fail("configuration (N = 1)")
        };
        for &x in PULSE_G.iter() {
            core_step(&mut ev1, x);
        }
        let rttf1 = ev1.clearance(0).and_then(|r| r.rttf_s);

        let o = selftest::outcome(&fw);
        say!(
            "selftest: {} samples, {} processed, {} overruns, {} read errors",
            SAMPLES,
            processed,
            overruns,
            read_errors
        );
        for i in 0..2 {
            say!(
                "selftest: clearance {}: RTTF {:?} s (closed form {} s), fire required at step {:?}",
                i,
                o.rttf_s[i],
                EXPECTED_RTTF_S[i],
                o.fire_required_step[i]
            );
        }
        say!(
            "selftest: fire line: {} pulse(s), fire step {:?}, seen high {}, phase {:?}, degraded {}",
            o.pulses,
            o.fire_step,
            fire_seen_high,
            phase!(o.phase),
            o.degraded
        );
        say!(
            "selftest: fire algorithm {}: fire step {:?} (computed on the host: {})",
            ALGORITHM_SPEC,
            o.sensor_fire_step,
            EXPECTED_FIRE_STEP
        );
        say!("selftest: Evaluator<1> alone: RTTF {:?} s", rttf1);
        say!(
            "selftest: size_of Evaluator<1> = {} B, Evaluator<2> = {} B, Firmware<2> = {} B",
            core::mem::size_of::<Evaluator<1>>(),
            core::mem::size_of::<Evaluator<2>>(),
            core::mem::size_of::<Firmware<2, FireLed>>()
        );
        if rttf1 != o.rttf_s[0] {
            fail("Evaluator<1> and Evaluator<2> disagree");
        }
        if !fire_seen_high || fw.fire_line().pin().is_high() {
            fail("fire line not pulsed, or left high");
        }
        match selftest::verdict(&o) {
            Ok(()) => {
                say!("selftest: PASS");
                debug::exit(debug::EXIT_SUCCESS);
            }
            Err(e) => {
                say_error!("selftest: FAIL: {:?}", e);
                debug::exit(debug::EXIT_FAILURE);
            }
        }
        #[allow(clippy::empty_loop)]
        loop {}
    }

    #[panic_handler]
    fn panic(_: &core::panic::PanicInfo) -> ! {
        say_error!("selftest: PANIC");
        debug::exit(debug::EXIT_FAILURE);
        #[allow(clippy::empty_loop)]
        loop {}
    }
}
