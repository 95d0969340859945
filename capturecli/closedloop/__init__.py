"""Closing the loop on the sensed object: pre-contact re-targeting and post-contact receding horizon."""
