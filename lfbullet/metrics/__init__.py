"""What a recorded run measured: mission metrics per robot and team, swarm metrics
(formation and flocking), and step-response figures (docs/results.md)."""
