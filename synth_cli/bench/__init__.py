"""`synth bench`: the paper's Fig. 4 (RegMult against InvDyn) for synth's own implementation."""
