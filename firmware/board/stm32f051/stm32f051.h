/* STM32F051 register definitions: only what the part firmware uses (RM0091). No CMSIS in Debian, and
 * a handful of registers do not need it. */
#ifndef TG_STM32F051_H
#define TG_STM32F051_H

#include <stdint.h>

#define TG_REG(addr) (*(volatile uint32_t*)(addr))

/* Reset and clock control */
#define RCC_BASE 0x40021000u
#define RCC_CR TG_REG(RCC_BASE + 0x00u)
#define RCC_CFGR TG_REG(RCC_BASE + 0x04u)
#define RCC_AHBENR TG_REG(RCC_BASE + 0x14u)
#define RCC_APB2ENR TG_REG(RCC_BASE + 0x18u)
#define RCC_APB1ENR TG_REG(RCC_BASE + 0x1Cu)
#define RCC_AHBENR_IOPAEN (1u << 17)
#define RCC_AHBENR_IOPBEN (1u << 18)
#define RCC_APB2ENR_SPI1EN (1u << 12)
#define RCC_APB2ENR_USART1EN (1u << 14)
#define RCC_APB1ENR_USART2EN (1u << 17)

/* GPIO */
#define GPIOA_BASE 0x48000000u
#define GPIOB_BASE 0x48000400u
#define GPIO_MODER(b) TG_REG((b) + 0x00u)
#define GPIO_OTYPER(b) TG_REG((b) + 0x04u)
#define GPIO_OSPEEDR(b) TG_REG((b) + 0x08u)
#define GPIO_PUPDR(b) TG_REG((b) + 0x0Cu)
#define GPIO_IDR(b) TG_REG((b) + 0x10u)
#define GPIO_ODR(b) TG_REG((b) + 0x14u)
#define GPIO_BSRR(b) TG_REG((b) + 0x18u)
#define GPIO_AFRL(b) TG_REG((b) + 0x20u)
#define GPIO_AFRH(b) TG_REG((b) + 0x24u)

/* USART */
#define USART1_BASE 0x40013800u
#define USART2_BASE 0x40004400u
#define USART_CR1(b) TG_REG((b) + 0x00u)
#define USART_CR2(b) TG_REG((b) + 0x04u)
#define USART_CR3(b) TG_REG((b) + 0x08u)
#define USART_BRR(b) TG_REG((b) + 0x0Cu)
#define USART_ISR(b) TG_REG((b) + 0x1Cu)
#define USART_ICR(b) TG_REG((b) + 0x20u)
#define USART_RDR(b) TG_REG((b) + 0x24u)
#define USART_TDR(b) TG_REG((b) + 0x28u)
#define USART_CR1_UE (1u << 0)
#define USART_CR1_RE (1u << 2)
#define USART_CR1_TE (1u << 3)
#define USART_CR1_RXNEIE (1u << 5)
#define USART_CR1_TCIE (1u << 6)
#define USART_CR1_TXEIE (1u << 7)
#define USART_CR3_HDSEL (1u << 3)
#define USART_ISR_ORE (1u << 3)
#define USART_ISR_RXNE (1u << 5)
#define USART_ISR_TC (1u << 6)
#define USART_ISR_TXE (1u << 7)
#define USART_ICR_ORECF (1u << 3)
#define USART_ICR_TCCF (1u << 6)

/* SPI */
#define SPI1_BASE 0x40013000u
#define SPI_CR1(b) TG_REG((b) + 0x00u)
#define SPI_CR2(b) TG_REG((b) + 0x04u)
#define SPI_SR(b) TG_REG((b) + 0x08u)
#define SPI_DR16(b) (*(volatile uint16_t*)((b) + 0x0Cu))
#define SPI_SR_RXNE (1u << 0)
#define SPI_SR_TXE (1u << 1)
#define SPI_SR_BSY (1u << 7)

/* Cortex-M0 core */
#define SYST_CSR TG_REG(0xE000E010u)
#define SYST_RVR TG_REG(0xE000E014u)
#define SYST_CVR TG_REG(0xE000E018u)
#define NVIC_ISER TG_REG(0xE000E100u)
#define USART1_IRQn 27
#define USART2_IRQn 28

/* 96-bit unique device id (factory-programmed) */
#define UID_BASE 0x1FFFF7ACu

#define TG_SYSCLK_HZ 8000000u /* HSI, the reset default */

#endif
