//! Names on the command line to buffer elements: `block.port` (every element) or
//! `block.port[i]`, and wires `block.port` (everything into an input port) or
//! `src.port->dst.port`. Every error names the argument and suggests a close name.

use ferrolink_blocks::suggest::did_you_mean;
use ferrolink_graph::Plan;

/// One named element of a buffer.
#[derive(Debug, Clone, PartialEq)]
pub struct Elem {
    /// `block.port` or `block.port[label]`.
    pub name: String,
    /// Index in the signal (outputs) or input (inputs) buffer.
    pub index: usize,
}

/// A wire to cut: the input elements it drives and the signals that drove them.
#[derive(Debug, Clone, PartialEq)]
pub struct Wire {
    /// As written.
    pub name: String,
    /// Destination input elements.
    pub dst: Vec<Elem>,
    /// Their sources, in the same order.
    pub src: Vec<Elem>,
}

/// `block.port[elem]` split; the element is an index or a label.
fn split(arg: &str) -> Result<(&str, &str, Option<&str>), String> {
    let (head, elem) = match arg.strip_suffix(']').and_then(|s| s.rsplit_once('[')) {
        Some((h, e)) => (h, Some(e)),
        None => (arg, None),
    };
    let (b, p) = head
        .rsplit_once('.')
        .ok_or_else(|| format!("`{arg}` is not `block.port` (nor `block.port[i]`)"))?;
    Ok((b, p, elem))
}

fn block(plan: &Plan, what: &str, arg: &str, path: &str) -> Result<usize, String> {
    plan.block_index(path).ok_or_else(|| {
        let hint = did_you_mean(path, plan.blocks.iter().map(|b| b.path.as_str()))
            .map(|s| format!("; did you mean `{s}`?"))
            .unwrap_or_default();
        format!("{what} `{arg}`: the diagram has no block `{path}`{hint}")
    })
}

fn unknown_port(
    what: &str,
    arg: &str,
    path: &str,
    port: &str,
    dir: &str,
    names: &[&str],
) -> String {
    let hint = did_you_mean(port, names.iter().copied())
        .map(|s| format!("; did you mean `{s}`?"))
        .unwrap_or_default();
    format!(
        "{what} `{arg}`: block `{path}` has no {dir} port `{port}`{hint} (its {dir} ports: {})",
        names.join(", ")
    )
}

/// The elements of port `spec` of width `width` an element selector picks.
fn pick(
    what: &str,
    arg: &str,
    port: &ferrolink_blocks::PortSpec,
    elem: Option<&str>,
) -> Result<Vec<usize>, String> {
    let Some(e) = elem else {
        return Ok((0..port.width).collect());
    };
    if let Ok(i) = e.parse::<usize>() {
        if i < port.width {
            return Ok(vec![i]);
        }
    }
    port.labels()
        .position(|l| l == e)
        .map(|i| vec![i])
        .ok_or_else(|| {
            format!(
                "{what} `{arg}`: port `{}` has {} element(s) ({}), no `{e}`",
                port.name,
                port.width,
                port.labels_joined(", ")
            )
        })
}

fn elem_name(path: &str, port: &ferrolink_blocks::PortSpec, i: usize) -> String {
    if port.width == 1 {
        format!("{path}.{}", port.name)
    } else {
        format!("{path}.{}[{}]", port.name, port.label(i))
    }
}

/// `--output`: any signal.
pub fn output(plan: &Plan, arg: &str) -> Result<Vec<Elem>, String> {
    let (path, port, elem) = split(arg).map_err(|e| format!("--output {e}"))?;
    let b = block(plan, "--output", arg, path)?;
    let spec = plan.blocks[b].block.spec();
    let Some(p) = spec.output_index(port) else {
        let names: Vec<&str> = spec.outputs().iter().map(|p| p.name.as_str()).collect();
        let mut msg = unknown_port("--output", arg, path, port, "output", &names);
        if spec.input_index(port).is_some() {
            msg.push_str(&format!(
                "; `{port}` is an input: name the output that drives it"
            ));
        }
        return Err(msg);
    };
    let ps = &spec.outputs()[p];
    let start = plan.output_range(b, p).start;
    Ok(pick("--output", arg, ps, elem)?
        .into_iter()
        .map(|i| Elem {
            name: elem_name(path, ps, i),
            index: start + i,
        })
        .collect())
}

/// `--input`: an injection into a block's input port.
pub fn input(plan: &Plan, arg: &str) -> Result<Vec<Elem>, String> {
    let (path, port, elem) = split(arg).map_err(|e| format!("--input {e}"))?;
    let b = block(plan, "--input", arg, path)?;
    let pb = &plan.blocks[b];
    let spec = pb.block.spec();
    let Some(p) = spec.input_index(port) else {
        let names: Vec<&str> = spec.inputs().iter().map(|p| p.name.as_str()).collect();
        let mut msg = unknown_port("--input", arg, path, port, "input", &names);
        if spec.output_index(port).is_some() {
            msg.push_str(&format!(
                "; `{arg}` is an output: an input is an injection added to a block input port"
            ));
        }
        return Err(msg);
    };
    let ps = &spec.inputs()[p];
    let start = pb.inputs.start + spec.input_offsets()[p];
    Ok(pick("--input", arg, ps, elem)?
        .into_iter()
        .map(|i| Elem {
            name: elem_name(path, ps, i),
            index: start + i,
        })
        .collect())
}

/// The name of signal element `s`.
fn signal_name(plan: &Plan, s: usize) -> String {
    for (b, pb) in plan.blocks.iter().enumerate() {
        if pb.outputs.contains(&s) {
            let spec = pb.block.spec();
            let offs = spec.output_offsets();
            let local = s - pb.outputs.start;
            let p = offs.iter().rposition(|&o| o <= local).unwrap_or(0);
            let _ = b;
            return elem_name(&pb.path, &spec.outputs()[p], local - offs[p]);
        }
    }
    format!("signal {s}")
}

/// `--open`: `dst.port` (every wire into that input port) or `src.port->dst.port`.
pub fn wire(plan: &Plan, arg: &str) -> Result<Wire, String> {
    let (from, to) = match arg.split_once("->") {
        Some((a, b)) => (Some(a.trim()), b.trim()),
        None => (None, arg.trim()),
    };
    let dst = input(plan, to).map_err(|e| e.replacen("--input", "--open", 1))?;
    let src_range = match from {
        Some(f) => {
            let o = output(plan, f).map_err(|e| e.replacen("--output", "--open", 1))?;
            Some(o.iter().map(|e| e.index).collect::<Vec<_>>())
        }
        None => None,
    };
    let mut w = Wire {
        name: arg.to_string(),
        dst: Vec::new(),
        src: Vec::new(),
    };
    for g in &plan.gathers {
        for i in 0..g.len {
            let (s, d) = (g.src + i, g.dst + i);
            let Some(e) = dst.iter().find(|e| e.index == d) else {
                continue;
            };
            if src_range.as_ref().is_some_and(|r| !r.contains(&s)) {
                continue;
            }
            w.dst.push(e.clone());
            w.src.push(Elem {
                name: signal_name(plan, s),
                index: s,
            });
        }
    }
    if w.dst.is_empty() {
        let into = plan
            .gathers
            .iter()
            .flat_map(|g| (0..g.len).map(move |i| (g.src + i, g.dst + i)))
            .filter(|(_, d)| dst.iter().any(|e| e.index == *d))
            .map(|(s, _)| signal_name(plan, s))
            .collect::<Vec<_>>();
        return Err(match (from, into.is_empty()) {
            (_, true) => format!("--open `{arg}`: no wire goes into `{to}` (it is not connected)"),
            (Some(f), false) => format!(
                "--open `{arg}`: there is no wire from `{f}` into `{to}`; `{to}` is driven by {}",
                into.join(", ")
            ),
            (None, false) => unreachable!("a wire into the port was found above"),
        });
    }
    Ok(w)
}
