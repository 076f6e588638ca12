fn main() {
    let path = std::env::args().nth(1).unwrap();
    match ferrolink_graph::compile_file(path.as_ref(), &[]) {
        Err(e) => eprintln!("{e}"),
        Ok(plan) => {
            println!(
                "schedule: {:?}",
                plan.schedule
                    .iter()
                    .map(|&b| plan.blocks[b].path.as_str())
                    .collect::<Vec<_>>()
            );
            let mut sim = ferrolink_graph::Simulator::new(&plan);
            let mut rec = ferrolink_graph::recorder::MemoryRecorder::new(1000);
            let out = sim.run(&mut rec, Default::default());
            println!("{out:?}");
            for (t, v) in rec.named(&plan, "motor.y").unwrap() {
                println!("{t:.2} {v:.5}");
            }
        }
    }
}
