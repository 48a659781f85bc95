use scalecert::certify::*;
use scalecert::network::Network;
use scalecert::spec::*;
#[test]
fn scratch() {
    let spec = Spec {
        name: "seed".into(), dimension: 2,
        topology: Topology { kind: TopologyKind::Circles { circles: 10 }, spacing: 0.4, leader: LeaderLinks::All },
        agent: AgentModel::HandPosition,
        protocol: Protocol { layers: 2, delay: Delay::Constant(0.33), leader_gains: vec![1.4342, 1.536, 0.4937], delayed_gains: vec![0.321, 0.436, 0.213], instant_gains: vec![0.0;3],
            coupling: scalecert::expr::parse("tanh(0.1*x)", &[scalecert::expr::Var::X]).unwrap() },
        disturbances: vec![],
        certificate: CertificateSettings { norm: Norm::Two, transform: TransformChoice::Auto, objective: Objective::Gain, coupling_box: None },
        simulation: SimulationSettings { horizon: 80.0, leader_velocity: vec![0.04, 0.0], rtol: 1e-8 },
        design: None,
    };
    let net = Network::build(&spec.topology).unwrap();
    for (norm, obj) in [(Norm::Two, Objective::Gain), (Norm::Two, Objective::Margin), (Norm::Two, Objective::Rate), (Norm::Inf, Objective::Gain), (Norm::One, Objective::Gain)] {
        let mut o = CertifyOptions::from_spec(&spec);
        o.norm = norm; o.objective = obj;
        let t = std::time::Instant::now();
        let c = certify(&spec, &net, &o).unwrap();
        eprintln!("{:?} {:?} {:?} in {:?}", norm, obj, c.search, t.elapsed());
        eprintln!("{}", c.render(&o.transform));
    }
}
