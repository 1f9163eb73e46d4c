"""The deterministic discrete-event simulator that hosts N module controllers."""
