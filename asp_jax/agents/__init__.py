"""Learners: ``ppo`` (Alice), ``td3`` (Bob; also DDPG), and their ``networks``."""
